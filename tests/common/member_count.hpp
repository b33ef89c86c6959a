#pragma once
// The number of members of an aggregate struct, counted by how many initializers it accepts
// (each initializer converts to whatever its member is). Lets a test compare a parameter
// struct's members with its describeFields() declarations.

#include <cstddef>

namespace quadsim::testing {

struct AnyInitializer {
  template <class T>
  operator T() const;  // declared only: used in unevaluated brace-initialization checks
};

template <class T, class... A>
constexpr std::size_t memberCount() {
  if constexpr (requires { T{A{}..., AnyInitializer{}}; })
    return memberCount<T, A..., AnyInitializer>();
  else
    return sizeof...(A);
}

}  // namespace quadsim::testing
