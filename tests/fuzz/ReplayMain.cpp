// Replays inputs through a fuzz target without libFuzzer: every file of the folders (and every
// file) named on the command line, in name order, so that a corpus and past crashes run as a
// plain test under any compiler. A folder that does not exist holds nothing to replay.

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <system_error>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t *data, std::size_t size);

namespace fs = std::filesystem;

int main(int argc, char **argv)
{
    std::vector<fs::path> inputs;
    for (int i = 1; i < argc; ++i) {
        const fs::path path(argv[i]);
        std::error_code ec;
        if (fs::is_directory(path, ec)) {
            for (const fs::directory_entry &entry : fs::recursive_directory_iterator(path, ec)) {
                if (entry.is_regular_file(ec))
                    inputs.push_back(entry.path());
            }
        } else if (fs::is_regular_file(path, ec)) {
            inputs.push_back(path);
        } else {
            std::printf("%s: not there, nothing to replay\n", argv[i]);
        }
    }
    std::sort(inputs.begin(), inputs.end());

    for (const fs::path &input : inputs) {
        std::printf("%s\n", input.c_str());
        std::fflush(stdout); // a crash names the input that caused it
        std::ifstream in(input, std::ios::binary);
        std::vector<std::uint8_t> data{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
        data.shrink_to_fit(); // exactly the input's size, as libFuzzer passes it
        LLVMFuzzerTestOneInput(data.data(), data.size());
    }
    std::printf("replayed %zu inputs\n", inputs.size());
    return 0;
}
