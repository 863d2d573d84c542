// Fixture for rtl_subset_check: exactly 9 violations outside test-only blocks (the test
// expects 9). Words in comments do not count: float double new delete std::vector.
#pragma once
#include <vector>                 // 1: container header
struct Bad {
  float gain;                     // 2
  int* p = new int[4];            // 3
  void f() { delete[] p; }        // 4
  std::vector<int> v;             // 5 (the header above is 1)
  double x = 0;                   // 6
  int y = static_cast<int>(2.5);  // 7: floating literal
  const char* s = "new double";   // not code: a string literal
  std::array<int, 2> a;           // 8
  unsigned z = 1e3;               // 9: floating literal
};
#ifndef __SYNTHESIS__
#include <string>
inline std::string name() { return std::string("fine: test-only"); }
inline double ok = 1.0;
#if 1
inline float nested_ok = 2.0f;
#endif
#endif
#if !defined(__SYNTHESIS__)
inline double also_ok = 0.5;
#else
inline unsigned synth_only = 3;  // fine
#endif
