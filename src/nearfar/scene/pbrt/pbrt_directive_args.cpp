#include "nearfar/scene/pbrt/pbrt_directive_args.h"

#include <cmath>
#include <cstdlib>

namespace nearfar::pbrt {

std::string read_string(Tokenizer& tokens, const Token& d, const char* what) {
  Token t = tokens.next();
  if (!t.is(Token::Kind::kString))
    throw Error(t.is(Token::Kind::kEnd) ? d.where : t.where,
                concat(d.text, ": expected ", what, " (a quoted string), got ", describe(t)));
  return t.text;
}

std::vector<float> read_numbers(Tokenizer& tokens, const Token& d, size_t n) {
  std::vector<float> v;
  const bool bracket = tokens.peek().is(Token::Kind::kOpenBracket);
  if (bracket) tokens.next();
  while (v.size() < n) {
    Token t = tokens.next();
    if (!t.is(Token::Kind::kNumber))
      throw Error(t.is(Token::Kind::kEnd) ? d.where : t.where,
                  concat(d.text, ": expected ", n, " numbers, got ", describe(t), " after ", v.size()));
    char* end = nullptr;
    const double x = std::strtod(t.text.c_str(), &end);
    if (end != t.text.c_str() + t.text.size() || !std::isfinite(x))
      throw Error(t.where, concat(d.text, ": '", t.text, "' is not a number"));
    v.push_back(float(x));
  }
  if (bracket) {
    Token t = tokens.next();
    if (!t.is(Token::Kind::kCloseBracket))
      throw Error(t.is(Token::Kind::kEnd) ? d.where : t.where,
                  concat(d.text, ": expected ']' after ", n, " numbers, got ", describe(t)));
  }
  return v;
}

ParamList read_params(Tokenizer& tokens, const Token& d, const std::string& context) {
  ParamList p(context, d.where);
  p.parse(tokens);
  return p;
}

}  // namespace nearfar::pbrt
