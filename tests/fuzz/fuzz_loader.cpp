// libFuzzer target: any bytes as a model file. The loader must either return a Model or throw
// a ModelError; a model that loads is derived too (derive() must finish or throw). Anything
// else — a crash, a sanitizer report, a hang (-timeout) or a blow-up (-rss_limit_mb) — is a
// bug; scripts/fuzz/run.sh builds and runs this, and each finding becomes a file in
// tests/models/hostile/.
#include "derive/derivation.hpp"
#include "load/loader.hpp"

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  mechgen::Model model;
  try {
    model = mechgen::parse_model(text, "fuzz.yaml");
  } catch (const mechgen::ModelError& error) {
    (void)error.formatted();
    return 0;
  }
  // MECHGEN_FUZZ_LOADER_ONLY=1: stop after loading (derivation of a large model is slow)
  static const bool loader_only = std::getenv("MECHGEN_FUZZ_LOADER_ONLY") != nullptr;
  if (loader_only) return 0;
  try {
    (void)mechgen::derive(model);
  } catch (const std::exception&) {
    // derivation's errors are reported by the CLI; the fuzzer looks for crashes and hangs
  }
  return 0;
}
