// Reading a directive's arguments: a quoted string, a fixed count of numbers (bracketed or not),
// a parameter list. `d` is the directive; problems are Errors at the offending token, or at the
// directive when the file ends.
#pragma once

#include <string>
#include <vector>

#include "nearfar/scene/pbrt/pbrt_params.h"
#include "nearfar/scene/pbrt/pbrt_tokenizer.h"

namespace nearfar::pbrt {

// `what` names the argument in the message: "the shape type".
std::string read_string(Tokenizer& tokens, const Token& d, const char* what);
// n finite numbers, optionally inside brackets.
std::vector<float> read_numbers(Tokenizer& tokens, const Token& d, size_t n);
// `context` names the owner in parameter messages: 'Shape "sphere"'.
ParamList read_params(Tokenizer& tokens, const Token& d, const std::string& context);

}  // namespace nearfar::pbrt
