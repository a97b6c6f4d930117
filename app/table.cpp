#include "app/table.hpp"

#include <fmt/format.h>

#include <algorithm>

namespace flexgrip::app {

namespace {
// display width of UTF-8 text: count code points (every symbol used here is one column)
std::size_t width(const std::string& s) {
  return static_cast<std::size_t>(std::count_if(s.begin(), s.end(), [](char c) {
    return (static_cast<unsigned char>(c) & 0xC0) != 0x80;
  }));
}
}  // namespace

std::string Table::markdown() const {
  std::vector<std::size_t> w(header_.size(), 3);
  for (std::size_t c = 0; c < header_.size(); ++c) w[c] = std::max(w[c], width(header_[c]));
  for (const auto& r : rows_)
    for (std::size_t c = 0; c < r.size() && c < w.size(); ++c) w[c] = std::max(w[c], width(r[c]));
  auto line = [&](const std::vector<std::string>& cells) {
    std::string s = "|";
    for (std::size_t c = 0; c < w.size(); ++c) {
      const std::string cell = c < cells.size() ? cells[c] : "";
      const std::string pad(w[c] - width(cell), ' ');
      s += " " + (c == 0 ? cell + pad : pad + cell) + " |";
    }
    return s + "\n";
  };
  std::string out = line(header_);
  out += "|";
  for (std::size_t c = 0; c < w.size(); ++c)
    out += c == 0 ? " " + std::string(w[c], '-') + " |" : " " + std::string(w[c] - 1, '-') + ": |";
  out += "\n";
  for (const auto& r : rows_) out += line(r);
  return out;
}

std::string Table::csv() const {
  auto quote = [](const std::string& s) {
    if (s.find_first_of(",\"\n") == std::string::npos) return s;
    std::string q = "\"";
    for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
    return q + "\"";
  };
  auto line = [&](const std::vector<std::string>& cells) {
    std::string s;
    for (std::size_t c = 0; c < cells.size(); ++c) s += (c ? "," : "") + quote(cells[c]);
    return s + "\n";
  };
  std::string out = line(header_);
  for (const auto& r : rows_) out += line(r);
  return out;
}

std::string sig(double v, int digits) { return fmt::format("{:.{}g}", v, digits); }
std::string fixed(double v, int decimals) { return fmt::format("{:.{}f}", v, decimals); }

std::string id_list(const std::vector<int>& ids) {
  if (ids.empty()) return "none";
  std::string s;
  for (int id : ids) s += (s.empty() ? "" : ",") + std::to_string(id);
  return s;
}

}  // namespace flexgrip::app
