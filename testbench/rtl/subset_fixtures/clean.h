// Fixture for rtl_subset_check: no violations (hex literals, sc_uint, std::uint32_t, 'x').
#pragma once
#include <cstdint>
inline constexpr std::uint32_t kMask = 0xE5FFu;
inline constexpr char kSep = '.';
inline constexpr unsigned kDigits = 1'000;
