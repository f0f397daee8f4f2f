// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <cassert>
#include <string>
#include <utility>
#include <variant>

namespace coil {

/// An error meant for a person: says what is wrong and where (file, line, field, value).
struct Error {
    std::string message;
};

/// A value or an Error. Core functions return this instead of throwing; the caller must
/// look at it ([[nodiscard]]). Accessing value() of an error is a programming error.
template <typename T>
class [[nodiscard]] Result {
public:
    Result(T value) : m_state(std::in_place_index<0>, std::move(value)) {}
    Result(Error error) : m_state(std::in_place_index<1>, std::move(error)) {}

    bool ok() const { return m_state.index() == 0; }
    explicit operator bool() const { return ok(); }

    const T &value() const & { assert(ok()); return std::get<0>(m_state); }
    T &value() & { assert(ok()); return std::get<0>(m_state); }
    T &&value() && { assert(ok()); return std::get<0>(std::move(m_state)); }

    const std::string &error() const { assert(!ok()); return std::get<1>(m_state).message; }

private:
    std::variant<T, Error> m_state;
};

/// Success or an Error, for operations that produce no value.
class [[nodiscard]] Status {
public:
    Status() = default;
    Status(Error error) : m_error(std::move(error.message)), m_ok(false) {}

    bool ok() const { return m_ok; }
    explicit operator bool() const { return m_ok; }
    const std::string &error() const { assert(!m_ok); return m_error; }

private:
    std::string m_error;
    bool m_ok = true;
};

} // namespace coil
