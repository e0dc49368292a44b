"""docs/api.md shows examples/user-project/skeleton_test.cpp whole, as CI compiles it.

Usage: api_doc_test.py SOURCE_DIR"""

import pathlib
import sys

source = pathlib.Path(sys.argv[1])
doc = (source / "docs/api.md").read_text()
code = (source / "examples/user-project/skeleton_test.cpp").read_text()
marker = "<!-- examples/user-project/skeleton_test.cpp -->\n```cpp\n"
if marker + code + "```" not in doc:
    sys.exit("docs/api.md: the skeleton differs from examples/user-project/skeleton_test.cpp")
print("docs/api.md shows the skeleton the user project compiles")
