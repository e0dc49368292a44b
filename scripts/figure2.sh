#!/usr/bin/env bash
# Reproduces Lin & Hsu §5: Figure 2 (mean time to finish against M, one line per N, deadlock
# cases excluded), the deadlock frequency per (N, M), and the detection-against-priority
# comparison on the same cases, over examples/random/figure2.toml and deadlocks.toml. Writes docs/figures/figure2.{png,svg} and
# docs/figures/figure2-tables.md; the run data goes to build/figure2/.
#
#   scripts/figure2.sh                 # 100 runs per point, seed 1 (the committed figure)
#   RUNS=20 SEED=7 scripts/figure2.sh  # smaller or other draws
#   REUSE=1 scripts/figure2.sh         # redraw the figure and tables from the last runs
#
# Needs gnuplot (scripts/install-deps.sh installs it).
set -euo pipefail
cd "$(dirname "$0")/.."

runs=${RUNS:-100}
seed=${SEED:-1}
data=build/figure2
figures=docs/figures
mkdir -p "$data" "$figures"

if [[ ! -x build/sortcheck ]]; then
  cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
fi
cmake --build build --target sortcheck >/dev/null

# simulate FAMILY NAME STRATEGIES: the runs of one family into $data/NAME.csv.
simulate() {
  local status=0
  ./build/sortcheck simulate "$1" --runs "$runs" --seed "$seed" --strategy "$3" \
    --csv "$data/$2.csv" --out "$data/$2-traces" --quiet >"$data/$2-summary.txt" || status=$?
  if ((status == 2)); then
    cat "$data/$2-summary.txt" >&2
    exit 2
  fi
}
start=$(date +%s%N)
if [[ -z ${REUSE:-} ]]; then
  # The first set is the one the others are paired against (common draws: the same
  # random numbers for every set of a case, so sets that act alike run alike).
  simulate examples/random/figure2.toml figure2 priority,detection
  simulate examples/random/deadlocks.toml deadlocks priority,detection,base
  ms=$((($(date +%s%N) - start) / 1000000))
  echo "$((ms / 1000)).$(printf "%03d" $((ms % 1000)))" >"$data/seconds"
fi
seconds=$(cat "$data/seconds" 2>/dev/null || echo "?")

# Per family: a case is one drawn scenario (point, run); a deadlock case is one where the
# paper's deadlock configuration occurred in some set's run of it. Figure 2 leaves out the
# deadlock cases and any case a run of which did not finish.
# CSV columns: 1 point, 2 run, 3 strategy, 5 agents, 6 objects, 9 outcome, 12 time_units,
# 13 deadlock_seen.
tables() {
  awk -F, -v dat="$2" -v runs="$runs" -v title="$3" '
    NR == 1 { next }
    {
      key = $1 "," $2
      n[$1] = $5; m[$1] = $6
      if ($13 == 1) { dl[key] = 1; per[$1 "," $3]++ }
      if (!($3 in seen_set)) { seen_set[$3] = 1; sets[++nsets] = $3 }
      if ($9 != "finished") unfinished[key "," $3] = 1
      t[key "," $3] = $12
      cases[key] = $1
      if ($1 + 0 > last) last = $1 + 0
    }
    function compare(group, k,   d, q) {
      if ((k ",detection") in unfinished || (k ",priority") in unfinished) return
      d = t[k ",detection"]; q = t[k ",priority"]
      all[group]++
      if (d < q) { dw[group]++; dg[group] += (q - d) / q }
      else if (q < d) { pw[group]++; pg[group] += (d - q) / d }
      else tie[group]++
    }
    function row(group, label) {
      c = all[group]
      printf "| %s | %d | %.1f%% (%.2f%%) | %.1f%% (%.2f%%) | %.1f%% |\n", label, c, \
        c ? 100 * dw[group] / c : 0, dw[group] ? 100 * dg[group] / dw[group] : 0, \
        c ? 100 * pw[group] / c : 0, pw[group] ? 100 * pg[group] / pw[group] : 0, \
        c ? 100 * tie[group] / c : 0
    }
    END {
      for (k in cases) {
        p = cases[k]
        if (k in dl) { deadlocks[p]++; compare("deadlock", k); continue }
        compare("clean", k)
        if ((k ",detection") in unfinished || (k ",priority") in unfinished) continue
        for (s = 0; s < 2; s++) {
          name = s == 0 ? "detection" : "priority"
          x = t[k "," name]
          sum[p "," name] += x; sq[p "," name] += x * x; cnt[p "," name]++
        }
      }
      if (dat != "") {  # Figure 2 data: one block per N, rows M, mean, sd of both sets.
        printf "" > dat
        for (p = 0; p <= last; p++) {
          if (p > 0 && n[p] != n[p - 1]) printf "\n\n" >> dat
          for (s = 0; s < 2; s++) {
            name = s == 0 ? "detection" : "priority"
            c = cnt[p "," name]
            mean[s] = c ? sum[p "," name] / c : 0
            var = c > 1 ? (sq[p "," name] - c * mean[s] * mean[s]) / (c - 1) : 0
            sd[s] = var > 0 ? sqrt(var) : 0
          }
          printf "%d %d %.2f %.2f %.2f %.2f\n", n[p], m[p], mean[0], sd[0], mean[1], sd[1] >> dat
        }
      }
      printf "### %s\n\n", title
      legend = ""
      for (i = 1; i <= nsets; i++) legend = legend (i > 1 ? " / " : "") sets[i]
      printf "Deadlock cases per (N, M), out of %d cases per point; in brackets, the runs that\n", runs
      printf "reached the paper'"'"'s deadlock configuration under %s:\n\n", legend
      header = "| N \\ M |"; rule = "|---|"
      for (p = 0; p <= last && n[p] == n[0]; p++) { header = header " " m[p] " |"; rule = rule "---|" }
      print header; print rule
      for (p = 0; p <= last; p++) {
        if (p == 0 || n[p] != n[p - 1]) { if (p > 0) printf "\n"; printf "| %d |", n[p] }
        cell = ""
        for (i = 1; i <= nsets; i++) cell = cell (i > 1 ? "/" : "") (per[p "," sets[i]] + 0)
        printf " %d (%s) |", deadlocks[p] + 0, cell
      }
      printf "\n\nDetection against priority on the same cases (share faster, and by how much on average when faster):\n\n"
      printf "| cases | count | detection faster | priority faster | tie |\n|---|---|---|---|---|\n"
      row("clean", "without deadlock")
      row("deadlock", "with deadlock")
      printf "\n"
    }
  ' "$1"
}
# The summary's deadlock frequencies (Wilson intervals) and paired comparisons (Student's t
# interval of the mean difference in percent), as simulate printed them.
paired() {
  echo "As \`sortcheck simulate\` summarised the same runs (95% intervals):"
  echo
  grep -E '^(runs:|strategy |cases:|paired )' "$1" | sed 's/^/- /'
  echo
}
{
  echo "Generated by \`scripts/figure2.sh\` (RUNS=$runs SEED=$seed); the simulations took ${seconds} s"
  echo "on this machine. Time is in time units (sync); a case runs under each strategy set."
  echo
  tables "$data/figure2.csv" "$data/figure2.dat" "examples/random/figure2.toml (n_i uniform in 1..3)"
  paired "$data/figure2-summary.txt"
  echo "Least-squares line through Figure 2's means (detection), per N: is time linear in M?"
  echo
  echo "| N | time units per object | intercept | R^2 |"
  echo "|---|---|---|---|"
  awk 'NF == 6 {
         n = $1; c[n]++; sx[n] += $2; sy[n] += $3
         sxx[n] += $2 * $2; sxy[n] += $2 * $3; syy[n] += $3 * $3
       }
       END {
         for (n = 10; n <= 1000; n++) if (n in c) {
           k = c[n]; d = k * sxx[n] - sx[n] ^ 2
           b = (k * sxy[n] - sx[n] * sy[n]) / d; a = (sy[n] - b * sx[n]) / k
           r = (k * sxy[n] - sx[n] * sy[n]) / sqrt(d * (k * syy[n] - sy[n] ^ 2))
           printf "| %d | %.2f | %.0f | %.4f |\n", n, b, a, r * r
         }
       }' "$data/figure2.dat"
  echo
  tables "$data/deadlocks.csv" "" "examples/random/deadlocks.toml (n_i uniform in 1..10)"
  paired "$data/deadlocks-summary.txt"
} >"$data/tables.md"

gnuplot <<EOF
set terminal pngcairo size 1000,640 noenhanced
set output "$figures/figure2.png"
set key outside right top title "N"
set xlabel "objects M"
set ylabel "time units to finish (mean, error bars 1 sd)"
set title "Lin & Hsu Fig. 2 reproduced: ${runs} random cases per point, deadlock cases excluded\nsolid: detection, dashed: priority (100 x 100 area, n uniform in 1..3, seed ${seed})"
set grid
set style line 1 lc rgb "#1b9e77" lw 2
set style line 2 lc rgb "#d95f02" lw 2
set style line 3 lc rgb "#7570b3" lw 2
set style line 4 lc rgb "#e7298a" lw 2
set style line 5 lc rgb "#66a61e" lw 2
plot for [i=0:4] "$data/figure2.dat" index i using 2:3:4 with yerrorlines ls (i+1) title sprintf("%d", (i+1)*10), \
     for [i=0:4] "$data/figure2.dat" index i using 2:5 with lines ls (i+1) dt 2 notitle
set terminal svg size 1000,640 dynamic noenhanced
set output "$figures/figure2.svg"
replot
EOF

cp "$data/tables.md" "$figures/figure2-tables.md"
cat "$data/figure2-summary.txt" "$data/deadlocks-summary.txt"
echo "figure2: wrote $figures/figure2.png, $figures/figure2.svg, $figures/figure2-tables.md in ${seconds} s of simulation"
