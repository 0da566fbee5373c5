// prism_gltf_bench [FILE] [RUNS]: importGltf wall time (best and median of RUNS, default 5) for FILE (default
// ../shared DamagedHelmet.glb), with the image decoding share. Prints one line per figure.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "scene/gltf.h"

int main(int argc, char** argv) {
    const std::string file = argc > 1 ? argv[1]
                                      : std::string(PRISM_SHARED_DIR) +
                                            "/assets/models/DamagedHelmet/glTF-Binary/DamagedHelmet.glb";
    const int runs = argc > 2 ? std::max(1, std::atoi(argv[2])) : 5;
    auto time = [&](bool images) {
        std::vector<double> ms;
        for (int i = 0; i < runs; ++i) {
            const auto t0 = std::chrono::steady_clock::now();
            auto model = prism::scene::importGltf(file, {.decodeImages = images});
            const auto t1 = std::chrono::steady_clock::now();
            if (!model) {
                std::fprintf(stderr, "%s\n", model.error().c_str());
                std::exit(1);
            }
            ms.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
        }
        std::sort(ms.begin(), ms.end());
        return std::pair{ms.front(), ms[ms.size() / 2]};
    };
    const auto [best, median] = time(true);
    const auto [bestNoImages, medianNoImages] = time(false);
    std::printf("file: %s\n", file.c_str());
    std::printf("importGltf: best %.1f ms, median %.1f ms (%d runs)\n", best, median, runs);
    std::printf("without image decoding: best %.1f ms, median %.1f ms\n", bestNoImages, medianNoImages);
    return 0;
}
