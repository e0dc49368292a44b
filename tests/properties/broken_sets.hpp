#pragma once
/// Strategy sets broken on purpose, for tests that must catch them.

#include <cstdint>
#include <span>
#include <string_view>
#include <vector>

#include "model/strategies/base.hpp"

namespace sortcheck::testing {

/// select-partner takes every offer, however many slots are left: groups outgrow their
/// object's need (Lin & Hsu §3, strategy 3: exactly n_i - 1 partners).
struct TakesEveryOffer : model::Base {
  static constexpr std::string_view name = "takes-every-offer";
  static constexpr std::string_view summary = "broken on purpose: accepts every will-help";
  static model::PartnerChoice select_partners(const model::LocalView&,
                                              std::span<const model::Offer> offers, int) {
    std::vector<std::uint16_t> all;
    for (std::size_t i = 0; i < offers.size(); ++i) all.push_back(static_cast<std::uint16_t>(i));
    return {{all}, "every offer"};
  }
};

}  // namespace sortcheck::testing
