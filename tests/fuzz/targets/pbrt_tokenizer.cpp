// Fuzz target: the pbrt-v4 tokenizer alone, every token to the end (and described, as messages
// do). The loader target (pbrt_scene.cpp) reaches it too, but this one explores the lexical
// corner cases (escapes, comments, numbers) without the loader's early rejections.
#include <cstdlib>

#include "nearfar/scene/pbrt/pbrt_tokenizer.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return nearfar::fuzz::expect_error_or_success([&] {
    nearfar::pbrt::Tokenizer tokenizer(nearfar::fuzz::as_string(data, size), "fuzz.pbrt");
    for (;;) {
      // peek() must announce what next() returns.
      const nearfar::pbrt::Token::Kind peeked = tokenizer.peek().kind;
      const nearfar::pbrt::Token token = tokenizer.next();
      if (token.kind != peeked) std::abort();
      (void)nearfar::pbrt::describe(token);
      if (token.is(nearfar::pbrt::Token::Kind::kEnd)) break;
    }
  });
}
