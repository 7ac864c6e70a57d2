// The text-file primitives shared by the construction-time readers (mesh OBJ/PLY, spherical-harmonic
// coefficients): whole-file reading, line splitting, whitespace tokens and strict number parsing
// (std::from_chars: locale independent, the whole token must be a number, no silent overflow). No
// exceptions: each returns false/an error string and the reader names the file, line and field.
#pragma once

#include <charconv>
#include <cmath>
#include <cstdio>
#include <string>
#include <string_view>
#include <system_error>

namespace tse3gnc::io {

/// Reads the whole file into out; returns an empty string or the reason it could not.
inline std::string read_file(const std::string& path, std::string& out) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) return "cannot open '" + path + "'";
  out.clear();
  char buf[1 << 16];
  std::size_t n = 0;
  while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) out.append(buf, n);
  const bool bad = std::ferror(f) != 0;
  std::fclose(f);
  return bad ? "read error on '" + path + "'" : std::string();
}

/// Lines of a text ("\n", "\r\n" or "\r" endings); next() returns false at the end.
class Lines {
 public:
  explicit Lines(std::string_view text) noexcept : s_(text) {}
  bool next(std::string_view& line) noexcept {
    if (pos_ >= s_.size()) return false;
    std::size_t e = pos_;
    while (e < s_.size() && s_[e] != '\n' && s_[e] != '\r') ++e;
    line = s_.substr(pos_, e - pos_);
    pos_ = e;
    if (pos_ < s_.size()) pos_ += (s_[pos_] == '\r' && pos_ + 1 < s_.size() && s_[pos_ + 1] == '\n') ? 2 : 1;
    ++number_;
    return true;
  }
  int number() const noexcept { return number_; }  ///< 1-based number of the last line returned

 private:
  std::string_view s_;
  std::size_t pos_ = 0;
  int number_ = 0;
};

/// Whitespace-separated tokens of a line (commas count as blanks when asked).
class Tokens {
 public:
  explicit Tokens(std::string_view line, bool commas = false) noexcept : s_(line), commas_(commas) {}
  bool next(std::string_view& tok) noexcept {
    while (pos_ < s_.size() && blank(s_[pos_])) ++pos_;
    if (pos_ >= s_.size()) return false;
    const std::size_t b = pos_;
    while (pos_ < s_.size() && !blank(s_[pos_])) ++pos_;
    tok = s_.substr(b, pos_ - b);
    return true;
  }

 private:
  bool blank(char c) const noexcept {
    return c == ' ' || c == '\t' || c == '\v' || c == '\f' || c == '\0' || (commas_ && c == ',');
  }
  std::string_view s_;
  std::size_t pos_ = 0;
  bool commas_;
};

/// A whole token as a finite double (a leading '+' is accepted; nan, inf and overflow are rejected).
inline bool parse_finite(std::string_view tok, double& x) noexcept {
  if (!tok.empty() && tok[0] == '+') tok.remove_prefix(1);
  if (tok.empty() || tok[0] == '+') return false;
  const auto r = std::from_chars(tok.data(), tok.data() + tok.size(), x);
  return r.ec == std::errc() && r.ptr == tok.data() + tok.size() && std::isfinite(x);
}

/// A whole token as an integer in [lo, hi].
inline bool parse_int(std::string_view tok, long long lo, long long hi, long long& k) noexcept {
  if (!tok.empty() && tok[0] == '+') tok.remove_prefix(1);
  if (tok.empty() || tok[0] == '+') return false;
  const auto r = std::from_chars(tok.data(), tok.data() + tok.size(), k);
  return r.ec == std::errc() && r.ptr == tok.data() + tok.size() && k >= lo && k <= hi;
}

/// A token for an error message: at most 40 characters, non-printing bytes as '?'.
inline std::string quote(std::string_view tok) {
  std::string q = "'";
  for (std::size_t i = 0; i < tok.size() && i < 40; ++i) q += (tok[i] >= 32 && tok[i] < 127) ? tok[i] : '?';
  if (tok.size() > 40) q += "...";
  return q + "'";
}

}  // namespace tse3gnc::io
