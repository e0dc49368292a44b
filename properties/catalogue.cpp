#include "properties/catalogue.hpp"

#include <algorithm>
#include <array>
#include <stdexcept>

#include "checker/transition_system.hpp"
#include "properties/deadlock.hpp"
#include "properties/invariants.hpp"
#include "properties/timed.hpp"

namespace sortcheck::properties {

namespace {

using checker::Expectation;

[[nodiscard]] bool never(const model::ObjectSortingModel&, const model::WorldState&) {
  return false;
}

const std::array entries{
    CatalogueEntry{
        "safety",
        {"safety_group_complete_to_move", "Lin & Hsu §2: an object moves only with n_i agents",
         Expectation::Always, &group_complete_to_move, model::kReadsGroups}},
    CatalogueEntry{"safety",
                   {"safety_groups_within_need",
                    "Lin & Hsu §3, strategies 3-4: n_i - 1 partners, one group per agent",
                    Expectation::Always, &groups_within_need, model::kReadsGroups}},
    CatalogueEntry{"safety",
                   {"safety_group_members_at_object",
                    "Lin & Hsu §3, Fig. 1: (I-)WAITING and (I-)MOVING agents are at their object",
                    Expectation::Always, &group_members_at_object, model::kReadsGroups}},
    CatalogueEntry{"safety",
                   {"safety_no_lost_message", "protocol.md §4: no message is lost",
                    Expectation::Always, &reply_exchange_open, model::kReadsReplies}},
    CatalogueEntry{"safety",
                   {"safety_channel_bound", "protocol.md §4: channels stay within their bound",
                    Expectation::Always, &channels_within_bound, model::kReadsFlags}},
    CatalogueEntry{
        "safety",
        {"safety_protocol_consistent", "Lin & Hsu §3, Fig. 1: every message has a transition",
         Expectation::Always, &protocol_consistent, model::kReadsFlags}},
    CatalogueEntry{
        "deadlock",
        {"deadlock",
         "Lin & Hsu §4: all agents in WAITING or I-WAITING, nothing in flight, task unfinished",
         Expectation::Always, &no_paper_deadlock, model::kReadsDeadlock}},
    CatalogueEntry{
        "stuck",
        {"stuck", "protocol.md §4: an unfinished state whose only successor is itself, or none",
         Expectation::AtTerminal, &never, 0}},
    CatalogueEntry{"termination",
                   {"termination",
                    "protocol.md §4: from every reachable state the finished state is reachable "
                    "(AG EF finished), and no cycle of unfinished states (livelock)",
                    Expectation::Terminates, nullptr, model::kReadsFinished}},
    CatalogueEntry{"fact1",
                   {"fact1",
                    "Lin & Hsu §4, Fact 1: the objects of a deadlock are large and were found "
                    "in the same time unit",
                    Expectation::Always, &fact1},
                   model::Semantics::Sync},
    CatalogueEntry{"fact1",
                   {"fact1_concurrent",
                    "Lin & Hsu §4, Fact 1 under async: the objects of a deadlock are large and "
                    "were found concurrently (no agent answered the help for one before "
                    "another was found)",
                    Expectation::Always, &fact1_concurrent},
                   model::Semantics::Async},
    CatalogueEntry{"lemma1",
                   {"lemma1",
                    "Lin & Hsu §4.1, Lemma 1: |W| > 0 not falling for 2MTT time units means "
                    "deadlock",
                    Expectation::Always, &lemma1},
                   model::Semantics::Sync},
    CatalogueEntry{"theorem1",
                   {"theorem1",
                    "Lin & Hsu §4.1, Theorem 1: an agent in (I-)WAITING for 2(N-1)MTT time "
                    "units means deadlock",
                    Expectation::Always, &theorem1}},
    CatalogueEntry{"theorem2",
                   {"theorem2",
                    "Lin & Hsu §4.3, Theorem 2: no deadlock on objects that admit a feasible "
                    "sequence",
                    Expectation::Always, &theorem2}},
};

constexpr std::array<std::string_view, 8> contract{"safety", "deadlock", "stuck",    "termination",
                                                   "fact1",  "lemma1",   "theorem1", "theorem2"};

[[nodiscard]] bool implemented(std::string_view group) {
  return std::any_of(entries.begin(), entries.end(),
                     [&](const CatalogueEntry& e) { return e.group == group; });
}

}  // namespace

std::span<const CatalogueEntry> catalogue() { return entries; }
std::span<const std::string_view> contract_groups() { return contract; }

std::optional<bool> fails_at(const model::ObjectSortingModel& m, const Property& p,
                             const model::WorldState& s) {
  switch (p.expectation) {
    case checker::Expectation::Always: return !p.holds(m, s);
    case checker::Expectation::AtTerminal:
      return checker::only_self_loops(m, s) && !m.is_valid_end(s) && !p.holds(m, s);
    default: return std::nullopt;
  }
}

const Property* find(std::string_view name) {
  for (const auto& e : entries)
    if (e.property.name == name) return &e.property;
  return nullptr;
}

std::string_view group_of(std::string_view name) {
  for (const auto& e : entries)
    if (e.property.name == name) return e.group;
  return name;
}

bool Selection::needs_monitors() const {
  return std::any_of(groups.begin(), groups.end(), [](const std::string& g) {
    return g == "fact1" || g == "lemma1" || g == "theorem1";
  });
}

std::vector<std::string> Selection::sync_only() const {
  std::vector<std::string> out;
  const auto in = [](std::string_view g) {
    return [g](const CatalogueEntry& e) { return e.group == g; };
  };
  for (const auto& g : groups)
    if (std::any_of(entries.begin(), entries.end(), in(g)) &&
        std::all_of(entries.begin(), entries.end(), [&](const CatalogueEntry& e) {
          return !in(g)(e) || e.only == model::Semantics::Sync;
        }))
      out.push_back(g);
  return out;
}

void Selection::drop(const std::vector<std::string>& names) {
  for (const auto& g : names) {
    std::erase(groups, g);
    std::erase_if(properties, [&](const Property& p) { return group_of(p.name) == g; });
    not_checked.push_back(g);
  }
}

Selection select(std::string_view list, model::Semantics semantics) {
  std::vector<std::string_view> wanted;
  for (std::size_t start = 0; start <= list.size();) {
    const std::size_t comma = std::min(list.find(',', start), list.size());
    const std::string_view item = list.substr(start, comma - start);
    if (item.empty()) throw std::invalid_argument("empty name in property list");
    wanted.push_back(item);
    start = comma + 1;
  }
  const bool all = std::find(wanted.begin(), wanted.end(), "all") != wanted.end();
  Selection sel;
  sel.all = all;
  for (const std::string_view w : wanted) {
    if (w == "all") continue;
    if (std::find(contract.begin(), contract.end(), w) == contract.end())
      throw std::invalid_argument(
          "unknown property '" + std::string(w) +
          "' (expected a comma list of safety, deadlock, stuck, termination, "
          "fact1, lemma1, theorem1, theorem2, or all)");
    if (!implemented(w))
      throw std::invalid_argument("property '" + std::string(w) +
                                  "' is not implemented in this version; nothing was checked");
  }
  for (const std::string_view g : contract) {
    const bool chosen = all || std::find(wanted.begin(), wanted.end(), g) != wanted.end();
    if (!chosen) continue;
    if (!implemented(g)) {
      sel.not_checked.emplace_back(g);
      continue;
    }
    sel.groups.emplace_back(g);
    for (const auto& e : entries)
      if (e.group == g && e.only.value_or(semantics) == semantics)
        sel.properties.push_back(e.property);
  }
  // A state that overflowed a channel or met an unexpected message has no successors, so
  // without these two it would end its run silently: they are always checked.
  if (std::find(sel.groups.begin(), sel.groups.end(), "safety") == sel.groups.end()) {
    sel.groups.emplace_back("integrity");
    for (const auto& e : entries)
      if (e.property.name == "safety_channel_bound" ||
          e.property.name == "safety_protocol_consistent")
        sel.properties.push_back(e.property);
  }
  return sel;
}

}  // namespace sortcheck::properties
