#pragma once
/// Every property sortcheck can check, by name, as the CLI's `--property` spells them.

#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "checker/property.hpp"
#include "model/object_sorting_model.hpp"

namespace sortcheck::properties {

using Property = checker::Property<model::ObjectSortingModel>;

/// A property and the `--property` group that selects it ("safety" has several).
struct CatalogueEntry {
  std::string_view group;
  Property property;
  /// The one semantics the property is read under, if it is bound to one: Fact 1 has a
  /// form for each (time units under sync, happens-before under async).
  std::optional<model::Semantics> only{};
};

/// All implemented properties, in checking order.
[[nodiscard]] std::span<const CatalogueEntry> catalogue();

/// The groups the CLI contract names (cli.md), implemented or not, in its order.
[[nodiscard]] std::span<const std::string_view> contract_groups();

/// The property called `name`, or null.
[[nodiscard]] const Property* find(std::string_view name);

/// Whether `p` fails at `s`, the last state of a run: an `Always` property by its
/// predicate; an at-terminal one (`stuck`) when `s` is also terminal (its only successors
/// are itself) and unfinished. Empty for one no single state can judge (termination).
[[nodiscard]] std::optional<bool> fails_at(const model::ObjectSortingModel& m, const Property& p,
                                           const model::WorldState& s);

/// The group of the property called `name` ("safety_channel_bound" -> "safety").
[[nodiscard]] std::string_view group_of(std::string_view name);

/// The selection parsed from "safety,deadlock" or "all".
struct Selection {
  std::vector<Property> properties;
  std::vector<std::string> groups;       ///< Checked, in contract order.
  std::vector<std::string> not_checked;  ///< Named by the contract but not checked.
  bool all = false;                      ///< The list said `all`.
  /// A timed claim is selected: the model must keep ModelOptions::monitors.
  [[nodiscard]] bool needs_monitors() const;
  /// The selected groups with no form under async: they read the sync clock.
  [[nodiscard]] std::vector<std::string> sync_only() const;
  /// Moves the groups `names` from the checked to the not-checked ones.
  void drop(const std::vector<std::string>& names);
};

/// Parses a `--property` list. Throws std::invalid_argument naming an unknown group, or a
/// group that this build does not implement yet (so nothing unchecked is reported held).
/// `all` selects every implemented group and lists the rest in `not_checked`. The channel
/// bound and protocol consistency are always selected ("integrity" when safety is not).
/// A group's properties are those read under `semantics`; one with none under async is
/// still selected, for the caller to drop (sync_only()).
[[nodiscard]] Selection select(std::string_view list,
                               model::Semantics semantics = model::Semantics::Sync);

}  // namespace sortcheck::properties
