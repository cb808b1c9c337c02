#pragma once
// Logging: spdlog, with fmt's formatter compiled once, in the library.
//
// spdlog formats through fmt::detail::vformat_to<char>. libfmt 9 instantiates it in the shared
// library (its format.cc), but its header does not declare the instantiation, so every translation
// unit that logged compiled the whole formatter again: 2 s and 75 KB of code per unit, a sixth of
// devre's build (docs/BENCHMARKS.md, "Build"). The explicit instantiation declaration below says
// that the library has it; the code is the same, linked instead of copied.
//
// Include this instead of <spdlog/spdlog.h>.

#include <spdlog/spdlog.h>

#if defined(FMT_VERSION) && FMT_VERSION >= 90000 && FMT_VERSION < 100000 && !defined(FMT_HEADER_ONLY)
FMT_BEGIN_NAMESPACE
namespace detail {
extern template void vformat_to<char>(buffer<char>&, basic_string_view<char>,
                                      basic_format_args<FMT_BUFFER_CONTEXT(type_identity_t<char>)>, locale_ref);
}  // namespace detail
FMT_END_NAMESPACE
#endif
