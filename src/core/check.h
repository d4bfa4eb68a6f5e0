// Copyright (c) 2026 mocap-render authors. MIT licence.
//
// CHECK/DCHECK for programmer errors (broken invariants), never for bad input: bad input is an
// Error value (core/error.h). A failed check prints the condition, both operands for the _EQ/_LT
// forms, and the source location, then aborts. DCHECK compiles to nothing in release builds.
#pragma once

#include <sstream>
#include <string>

namespace mocap::core {

[[noreturn]] void CheckFailed(const char* file, int line, const std::string& what);

template <typename A, typename B>
std::string CheckOperands(const char* expr, const A& a, const B& b) {
    std::ostringstream os;
    os << expr << " (" << a << " vs. " << b << ")";
    return os.str();
}

}  // namespace mocap::core

#define CHECK(cond)                                                         \
    do {                                                                    \
        if (!(cond)) ::mocap::core::CheckFailed(__FILE__, __LINE__, #cond); \
    } while (false)

#define MOCAP_CHECK_OP(a, op, b)                                                                \
    do {                                                                                        \
        const auto& mocap_check_a = (a);                                                        \
        const auto& mocap_check_b = (b);                                                        \
        if (!(mocap_check_a op mocap_check_b))                                                  \
            ::mocap::core::CheckFailed(                                                         \
                __FILE__, __LINE__,                                                             \
                ::mocap::core::CheckOperands(#a " " #op " " #b, mocap_check_a, mocap_check_b)); \
    } while (false)

#define CHECK_EQ(a, b) MOCAP_CHECK_OP(a, ==, b)
#define CHECK_NE(a, b) MOCAP_CHECK_OP(a, !=, b)
#define CHECK_LT(a, b) MOCAP_CHECK_OP(a, <, b)
#define CHECK_LE(a, b) MOCAP_CHECK_OP(a, <=, b)
#define CHECK_GE(a, b) MOCAP_CHECK_OP(a, >=, b)

#ifdef NDEBUG
#define DCHECK(cond) \
    do {             \
    } while (false)
#define DCHECK_LT(a, b) DCHECK(true)
#define DCHECK_EQ(a, b) DCHECK(true)
#else
#define DCHECK(cond) CHECK(cond)
#define DCHECK_LT(a, b) CHECK_LT(a, b)
#define DCHECK_EQ(a, b) CHECK_EQ(a, b)
#endif
