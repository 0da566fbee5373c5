// Transparent huge pages for large host buffers. On this project's machine class the first touch of a 4 KiB page
// is the dominant cost of a fresh buffer (~11 us a page; THP is "madvise"), so buffers of several MiB that are
// filled once are advised before they are touched.
#pragma once
#include <cstddef>
#include <span>
#include <vector>

namespace prism::core {

// Asks Linux for transparent huge pages on the 2 MiB-aligned interior of [p, p + bytes). Only a hint: it fails
// harmlessly on memory that is not ordinary anonymous memory (a discrete GPU's BAR), and skips ranges under
// 4 MiB (at most one whole huge page inside).
void adviseHugePages(void* p, size_t bytes);

// A copy of `from` in a vector whose storage was advised before the copy touched it.
template <class T>
std::vector<T> hugePageCopy(std::span<const T> from) {
    std::vector<T> out;
    out.reserve(from.size());
    adviseHugePages(out.data(), from.size() * sizeof(T));
    out.assign(from.begin(), from.end());
    return out;
}

// n copies of `fill`, in storage advised before it was written.
template <class T>
std::vector<T> hugePageVector(size_t n, const T& fill = T()) {
    std::vector<T> out;
    out.reserve(n);
    adviseHugePages(out.data(), n * sizeof(T));
    out.resize(n, fill);
    return out;
}

}  // namespace prism::core
