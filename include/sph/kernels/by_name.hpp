#pragma once
// Choose a kernel at run time by name and continue at compile time with its type:
//   sph::with_kernel<D, S>("wendland-c4", [&]<class K>(std::type_identity<K>) { run<K>(...); });
// Names: gaussian, cubic (or cubic-spline, m4), wendland-c2, wendland-c4.
#include <array>
#include <string>
#include <string_view>
#include <type_traits>

#include "sph/core/errors.hpp"
#include "sph/kernels/cubic_spline.hpp"
#include "sph/kernels/gaussian.hpp"
#include "sph/kernels/wendland.hpp"

namespace sph {

inline constexpr std::array<std::string_view, 4> kernel_names{"gaussian", "cubic", "wendland-c2", "wendland-c4"};

template <int D, class S = double, class F>
decltype(auto) with_kernel(std::string_view name, F&& f) {
  if (name == "gaussian") return f(std::type_identity<Gaussian<D, S>>{});
  if (name == "cubic" || name == "cubic-spline" || name == "m4") return f(std::type_identity<CubicSpline<D, S>>{});
  if (name == "wendland-c2") return f(std::type_identity<WendlandC2<D, S>>{});
  if (name == "wendland-c4") return f(std::type_identity<WendlandC4<D, S>>{});
  throw InputError(message("unknown kernel '", name, "' (expected one of: gaussian, cubic, wendland-c2, wendland-c4)"));
}

}  // namespace sph
