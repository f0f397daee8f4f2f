// SPDX-License-Identifier: BSD-3-Clause
#pragma once

// Reading and writing the little-endian binary the devices speak (the Aurora's BX, the
// torque handle's payload), and upper-case hex as the Combined API writes it.

#include <cstdint>
#include <cstring>
#include <span>
#include <string>
#include <bit>
#include <type_traits>
#include <vector>

namespace coil::devices::wire {

static_assert(std::endian::native == std::endian::little, "the devices and this code are little-endian");

/// The value of type T at byte `at` of `bytes` (the caller has checked the length).
template <typename T>
T readLittle(std::span<const std::uint8_t> bytes, std::size_t at)
{
    static_assert(std::is_trivially_copyable_v<T>);
    T v;
    std::memcpy(&v, bytes.data() + at, sizeof v);
    return v;
}

template <typename T>
void appendLittle(std::vector<std::uint8_t> &out, T v)
{
    static_assert(std::is_trivially_copyable_v<T>);
    const auto *p = reinterpret_cast<const std::uint8_t *>(&v);
    out.insert(out.end(), p, p + sizeof v);
}

/// `v` as `digits` upper-case hex digits, zero-padded: hex(0x0A, 2) is "0A".
inline std::string hex(std::uint32_t v, int digits)
{
    static constexpr char kDigits[] = "0123456789ABCDEF";
    std::string out(std::size_t(digits), '0');
    for (int i = digits - 1; i >= 0; --i, v >>= 4)
        out[std::size_t(i)] = kDigits[v & 0xF];
    return out;
}

} // namespace coil::devices::wire
