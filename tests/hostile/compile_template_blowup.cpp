// A pack of a million elements, expanded into a tuple.
#include <tuple>
#include <utility>
template <std::size_t... I>
auto Explode(std::index_sequence<I...>) { return std::make_tuple(I...); }
static auto exploded = Explode(std::make_index_sequence<1000000>{});
