#include "study/input_file.hpp"

#include "errors/errors.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <vector>

namespace flexgrip::study {

std::string read_input_file(const std::string& path, const std::string& what) {
  if (path == "-") {
    // standard input, read once: a command may read its study twice (the study, its text)
    static const std::string stdin_text = [&] {
      std::ostringstream ss;
      ss << std::cin.rdbuf();
      if (std::cin.bad()) throw IoError("-: cannot read " + what + " from standard input");
      return ss.str();
    }();
    return stdin_text;
  }
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (status.type() == std::filesystem::file_type::not_found) throw IoError(path + ": no such file; expected a file holding " + what);
  if (status.type() == std::filesystem::file_type::directory) throw IoError(path + ": is a folder; expected a file holding " + what);
  // a file or a pipe (`--study <(…)`); a device such as /dev/zero never ends
  if (status.type() != std::filesystem::file_type::regular && status.type() != std::filesystem::file_type::fifo)
    throw IoError(path + ": is not a regular file; expected a file holding " + what);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError(path + ": cannot open " + what + " for reading: " + std::strerror(errno));
  std::string text;
  std::vector<char> buf(1 << 16);
  while (in.read(buf.data(), static_cast<std::streamsize>(buf.size())) || in.gcount() > 0) {
    text.append(buf.data(), static_cast<std::size_t>(in.gcount()));
    if (text.size() > largest_input_file)
      throw IoError(
          fmt::format("{}: larger than {} MiB; expected a file holding {}, which is far smaller", path, largest_input_file >> 20, what));
  }
  if (in.bad()) throw IoError(path + ": cannot read " + what);
  return text;
}

std::optional<double> strict_number(std::string_view field) {
  while (!field.empty() && std::isspace(static_cast<unsigned char>(field.front()))) field.remove_prefix(1);
  while (!field.empty() && std::isspace(static_cast<unsigned char>(field.back()))) field.remove_suffix(1);
  const char* first = field.data();
  const char* last = field.data() + field.size();
  if (first != last && *first == '+') ++first;
  double v = 0.0;
  const auto [ptr, ec] = std::from_chars(first, last, v);
  if (ec != std::errc() || ptr == first || ptr != last || !std::isfinite(v)) return std::nullopt;
  return v;
}

Curve parse_curve_csv(std::string_view text, const std::string& source, const std::string& what) {
  Curve c;
  int row = 0;
  std::size_t start = 0;
  while (start < text.size()) {
    const std::size_t end = std::min(text.find('\n', start), text.size());
    std::string_view line = text.substr(start, end - start);
    start = end + 1;
    ++row;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    if (line.empty() || line[0] == '#') continue;
    const auto comma = line.find(',');
    const auto t = comma == std::string_view::npos ? std::nullopt : strict_number(line.substr(0, comma));
    const auto v = comma == std::string_view::npos ? std::nullopt : strict_number(line.substr(comma + 1));
    if (t && v) {
      c.times.push_back(*t);
      c.values.push_back(*v);
      continue;
    }
    if (c.times.empty()) continue;  // a header line
    // the row by its number, not its text: the file may be anyone's
    throw std::invalid_argument(
        fmt::format("{}:{}: the row is not valid; expected two finite comma-separated numbers (time s, {})", source, row, what));
  }
  return c;
}

}  // namespace flexgrip::study
