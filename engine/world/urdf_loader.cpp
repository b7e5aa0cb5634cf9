#include "world/urdf_loader.hpp"

#include <console_bridge/console.h>
#include <urdf_model/model.h>
#include <urdf_parser/urdf_parser.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <string_view>
#include <system_error>
#include <utility>

namespace asymov::world {

namespace fs = std::filesystem;

namespace {

using Kind = Diagnostic::Kind;

constexpr std::uintmax_t kMaxUrdfBytes = 64ull << 20;  // documented in the header
constexpr std::size_t kMaxXmlDepth = 256;  // TinyXML recurses per level: keep its stack safe
/// Numbers (positions, angles, sizes, limits, scales) lie within +-1e6, as in the world YAML.
constexpr double kMaxUrdfNumber = 1e6;
constexpr double kPi = 3.14159265358979323846;

// ------------------------------------------------------------------------------- reading

Diagnostic file_error(const std::string& path, Kind k, std::string msg, int line = 0, int col = 0) {
  return Diagnostic::at(k, path, line, col, std::move(msg));
}

std::variant<std::string, Diagnostic> read_text(const std::string& path) {
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (st.type() == fs::file_type::not_found)
    return file_error(path, Kind::Io, "cannot open: no such file; expected a URDF file");
  if (ec) return file_error(path, Kind::Io, "cannot open: " + ec.message());
  if (fs::is_directory(st))
    return file_error(path, Kind::Io, "cannot read: it is a directory; expected a URDF file");
  if (fs::is_regular_file(st)) {
    const std::uintmax_t size = fs::file_size(path, ec);
    if (!ec && size > kMaxUrdfBytes)
      return file_error(path, Kind::Limit,
                        "file is " + std::to_string(size >> 20) + " MiB, over the limit of " +
                            std::to_string(kMaxUrdfBytes >> 20) + " MiB for a URDF");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) return file_error(path, Kind::Io, std::string("cannot open: ") + std::strerror(errno));
  // Read in chunks, capped: pipes and special files have no size to check up front.
  std::string text;
  char buf[1 << 16];
  while (in) {
    in.read(buf, sizeof buf);
    text.append(buf, static_cast<std::size_t>(in.gcount()));
    if (text.size() > kMaxUrdfBytes)
      return file_error(
          path, Kind::Limit,
          "file is over the limit of " + std::to_string(kMaxUrdfBytes >> 20) + " MiB for a URDF");
  }
  if (in.bad()) return file_error(path, Kind::Io, "cannot read file");
  if (text.empty())
    return file_error(path, Kind::Syntax, "empty file; expected <robot name=\"...\">", 1, 1);
  return text;
}

// ----------------------------------------------------------------------------- positions

class LineMap {
 public:
  explicit LineMap(std::string_view text) {
    starts_.push_back(0);
    for (std::size_t i = 0; i < text.size(); ++i)
      if (text[i] == '\n') starts_.push_back(i + 1);
  }
  std::pair<int, int> at(std::size_t off) const {
    const auto it = std::upper_bound(starts_.begin(), starts_.end(), off);
    const std::size_t line = static_cast<std::size_t>(it - starts_.begin());
    return {static_cast<int>(line), static_cast<int>(off - starts_[line - 1] + 1)};
  }

 private:
  std::vector<std::size_t> starts_;
};

// ---------------------------------------------------------------------- XML (light DOM)
// urdfdom parses with TinyXML, which keeps no positions. This scanner checks that the text
// is well-formed and keeps each element's and attribute's offset, so that every message can
// point at the place it concerns.

struct XmlAttr {
  std::string_view name;
  std::string value;  ///< entities decoded, whitespace normalised to spaces (XML §3.3.3)
  std::size_t name_off = 0;
  std::size_t value_off = 0;  ///< first character after the opening quote
  bool plain = true;          ///< no entity: value[i] is at value_off + i
};

struct XmlElem {
  std::string_view tag;
  std::size_t off = 0;  ///< its '<'
  int parent = -1;
  std::vector<XmlAttr> attrs;
  std::vector<int> children;

  const XmlAttr* attr(std::string_view n) const {
    for (const XmlAttr& a : attrs)
      if (a.name == n) return &a;
    return nullptr;
  }
};

struct XmlDoc {
  std::vector<XmlElem> elems;
  int root = -1;

  const XmlElem* child(const XmlElem& e, std::string_view tag, std::size_t nth = 0) const {
    for (int c : e.children)
      if (elems[c].tag == tag && nth-- == 0) return &elems[c];
    return nullptr;
  }
  const XmlElem* first_child(const XmlElem& e) const {
    return e.children.empty() ? nullptr : &elems[e.children.front()];
  }
};

struct XmlError {
  std::size_t off = 0;
  std::string message;
  Kind kind = Kind::Syntax;
};

bool name_start(unsigned char c) {
  return std::isalpha(c) || c == '_' || c == ':' || c >= 0x80;
}
bool name_char(unsigned char c) {
  return name_start(c) || std::isdigit(c) || c == '-' || c == '.';
}
bool xml_space(char c) {
  return c == ' ' || c == '\t' || c == '\n' || c == '\r';
}

std::string show_char(char c) {
  const auto u = static_cast<unsigned char>(c);
  if (u >= 0x20 && u < 0x7f) return std::string("'") + c + "'";
  char b[8];
  std::snprintf(b, sizeof b, "0x%02x", u);
  return b;
}

void append_utf8(std::string& out, unsigned long cp) {
  if (cp < 0x80) {
    out += static_cast<char>(cp);
  } else if (cp < 0x800) {
    out += static_cast<char>(0xc0 | (cp >> 6));
    out += static_cast<char>(0x80 | (cp & 0x3f));
  } else if (cp < 0x10000) {
    out += static_cast<char>(0xe0 | (cp >> 12));
    out += static_cast<char>(0x80 | ((cp >> 6) & 0x3f));
    out += static_cast<char>(0x80 | (cp & 0x3f));
  } else {
    out += static_cast<char>(0xf0 | (cp >> 18));
    out += static_cast<char>(0x80 | ((cp >> 12) & 0x3f));
    out += static_cast<char>(0x80 | ((cp >> 6) & 0x3f));
    out += static_cast<char>(0x80 | (cp & 0x3f));
  }
}

class XmlScanner {
 public:
  XmlScanner(std::string_view s, XmlDoc& doc) : s_(s), doc_(doc) {}

  std::optional<XmlError> run() {
    if (auto e = check_bytes()) return e;
    std::size_t i = s_.substr(0, 3) == "\xEF\xBB\xBF" ? 3 : 0;  // UTF-8 byte-order mark
    bool root_closed = false;
    while (i < s_.size()) {
      if (s_[i] != '<') {
        const std::size_t j = std::min(s_.find('<', i), s_.size());
        if (stack_.empty()) {
          for (std::size_t k = i; k < j; ++k)
            if (!xml_space(s_[k]))
              return err(k, root_closed ? "text after the end of the root element"
                                        : "text before the root element; expected <robot>");
        }
        i = j;
        continue;
      }
      const std::string_view rest = s_.substr(i);
      if (rest.starts_with("<!--")) {
        const std::size_t e = s_.find("-->", i + 4);
        if (e == std::string_view::npos)
          return err(i, "unterminated comment: '<!--' without a closing '-->'");
        i = e + 3;
      } else if (rest.starts_with("<![CDATA[")) {
        if (stack_.empty()) return err(i, "CDATA section outside the root element");
        const std::size_t e = s_.find("]]>", i + 9);
        if (e == std::string_view::npos)
          return err(i, "unterminated CDATA section: '<![CDATA[' without a closing ']]>'");
        i = e + 3;
      } else if (rest.starts_with("<?")) {
        const std::size_t e = s_.find("?>", i + 2);
        if (e == std::string_view::npos)
          return err(i, "unterminated processing instruction: '<?' without a closing '?>'");
        i = e + 2;
      } else if (rest.starts_with("<!")) {
        if (!stack_.empty() || doc_.root >= 0)
          return err(i, "'<!' declaration inside the document; expected an element or a comment");
        auto e = skip_declaration(i);
        if (!e) return err(i, "unterminated declaration: '<!' without a closing '>'");
        i = *e;
      } else if (rest.starts_with("</")) {
        auto r = close_tag(i, root_closed);
        if (r.index() == 1) return std::get<XmlError>(std::move(r));
        i = std::get<std::size_t>(r);
      } else {
        if (root_closed || (stack_.empty() && doc_.root >= 0))
          return err(i, "a second root element; expected a single <robot> element");
        auto r = open_tag(i);
        if (r.index() == 1) return std::get<XmlError>(std::move(r));
        i = std::get<std::size_t>(r);
      }
    }
    if (!stack_.empty()) {
      const XmlElem& e = doc_.elems[stack_.back()];
      return err(e.off, "element <" + std::string(e.tag) +
                            "> is never closed (end of file); "
                            "expected </" +
                            std::string(e.tag) + "> or <" + std::string(e.tag) + " .../>");
    }
    if (doc_.root < 0) return err(0, "no XML element; expected <robot name=\"...\">");
    return std::nullopt;
  }

 private:
  XmlError err(std::size_t off, std::string msg, Kind k = Kind::Syntax) const {
    return XmlError{off, std::move(msg), k};
  }

  // XML text may not hold control bytes other than tab and line ends; TinyXML would also
  // stop reading at a NUL and silently drop the rest.
  std::optional<XmlError> check_bytes() const {
    for (std::size_t i = 0; i < s_.size(); ++i) {
      const auto c = static_cast<unsigned char>(s_[i]);
      if (c == 0) return err(i, "binary data (a NUL byte); expected URDF text");
      if ((c < 0x20 && c != '\t' && c != '\n' && c != '\r') || c == 0x7f)
        return err(i, "binary data (control byte " + show_char(s_[i]) + "); expected URDF text");
    }
    return std::nullopt;
  }

  std::size_t read_name(std::size_t i) const {
    if (i >= s_.size() || !name_start(static_cast<unsigned char>(s_[i]))) return i;
    while (i < s_.size() && name_char(static_cast<unsigned char>(s_[i]))) ++i;
    return i;
  }
  std::size_t skip_space(std::size_t i) const {
    while (i < s_.size() && xml_space(s_[i])) ++i;
    return i;
  }

  // <!DOCTYPE ...> with an optional [internal subset] and quoted literals.
  std::optional<std::size_t> skip_declaration(std::size_t i) const {
    int brackets = 0;
    for (std::size_t k = i + 2; k < s_.size(); ++k) {
      const char c = s_[k];
      if (c == '"' || c == '\'') {
        k = s_.find(c, k + 1);
        if (k == std::string_view::npos) return std::nullopt;
      } else if (c == '[') {
        ++brackets;
      } else if (c == ']') {
        --brackets;
      } else if (c == '>' && brackets <= 0) {
        return k + 1;
      }
    }
    return std::nullopt;
  }

  std::variant<std::size_t, XmlError> close_tag(std::size_t i, bool& root_closed) {
    const std::size_t b = i + 2, e = read_name(b);
    if (e == b) return err(i, "expected a tag name after '</'");
    const std::string_view name = s_.substr(b, e - b);
    const std::size_t k = skip_space(e);
    if (k >= s_.size() || s_[k] != '>')
      return err(k < s_.size() ? k : i,
                 "expected '>' to end the closing tag </" + std::string(name) + ">");
    if (stack_.empty())
      return err(i, "closing tag </" + std::string(name) + "> without an opening tag");
    const XmlElem& top = doc_.elems[stack_.back()];
    if (top.tag != name) {
      // When an enclosing element has that name, the open one lacks its end tag: point there.
      for (int s : stack_)
        if (doc_.elems[s].tag == name)
          return err(top.off, "element <" + std::string(top.tag) + "> is not closed before </" +
                                  std::string(name) + "> at " + where(i) + "; expected </" +
                                  std::string(top.tag) + "> or <" + std::string(top.tag) +
                                  " .../>");
      return err(i, "closing tag </" + std::string(name) + "> does not match <" +
                        std::string(top.tag) + "> opened at " + where(top.off));
    }
    stack_.pop_back();
    if (stack_.empty()) root_closed = true;
    return k + 1;
  }

  std::variant<std::size_t, XmlError> open_tag(std::size_t i) {
    const std::size_t b = i + 1, e = read_name(b);
    if (e == b)
      return err(i, "'<' not followed by a tag name; expected an element (write &lt; for '<')");
    if (stack_.size() >= kMaxXmlDepth)
      return err(i,
                 "elements nested deeper than " + std::to_string(kMaxXmlDepth) +
                     " levels (the documented limit)",
                 Kind::Limit);
    XmlElem el;
    el.tag = s_.substr(b, e - b);
    el.off = i;
    el.parent = stack_.empty() ? -1 : stack_.back();
    const std::string tag(el.tag);
    std::size_t k = e;
    while (true) {
      const std::size_t ws = k;
      k = skip_space(k);
      if (k >= s_.size())
        return err(i, "tag <" + tag + "> is not terminated (end of file); expected '>' or '/>'");
      bool self_closing = false;
      if (s_[k] == '/') {
        if (k + 1 >= s_.size() || s_[k + 1] != '>')
          return err(k, "expected '>' after '/' in tag <" + tag + ">");
        self_closing = true;
      }
      if (self_closing || s_[k] == '>') {
        const int idx = static_cast<int>(doc_.elems.size());
        if (el.parent >= 0)
          doc_.elems[el.parent].children.push_back(idx);
        else
          doc_.root = idx;
        doc_.elems.push_back(std::move(el));
        if (!self_closing) stack_.push_back(idx);
        return k + (self_closing ? 2 : 1);
      }
      if (s_[k] == '<')
        return err(i, "tag <" + tag + "> is not terminated before the '<' at " + where(k) +
                          "; expected '>' or '/>'");
      const std::size_t ne = read_name(k);
      if (ne == k)
        return err(k, "unexpected " + show_char(s_[k]) + " in tag <" + tag +
                          ">; expected an attribute name, '>' or '/>'");
      if (ws == k)
        return err(k, "expected a space before attribute '" + std::string(s_.substr(k, ne - k)) +
                          "' in tag <" + tag + ">");
      XmlAttr a;
      a.name = s_.substr(k, ne - k);
      a.name_off = k;
      const std::string an(a.name);
      if (el.attr(a.name)) return err(k, "duplicate attribute '" + an + "' in tag <" + tag + ">");
      k = skip_space(ne);
      if (k >= s_.size() || s_[k] != '=')
        return err(k < s_.size() ? k : a.name_off,
                   "attribute '" + an + "' has no value; expected " + an + "=\"...\"");
      k = skip_space(k + 1);
      if (k >= s_.size() || (s_[k] != '"' && s_[k] != '\''))
        return err(k < s_.size() ? k : a.name_off,
                   "value of attribute '" + an + "' is not quoted; expected " + an + "=\"...\"");
      const char q = s_[k];
      const std::size_t ve = s_.find(q, k + 1);
      if (ve == std::string_view::npos)
        return err(k, "value of attribute '" + an + "' has no closing quote");
      const std::string_view raw = s_.substr(k + 1, ve - k - 1);
      if (raw.find('<') != std::string_view::npos)
        return err(k, "'<' in the value of attribute '" + an + "'; is its closing " +
                          (q == '"' ? "'\"'" : "\"'\"") + " missing?");
      a.value_off = k + 1;
      if (auto bad = decode(raw, a))
        return err(a.value_off + *bad,
                   "unknown entity in the value "
                   "of attribute '" +
                       an +
                       "'; expected &lt; &gt; &amp; &quot; &apos; "
                       "or &#N; (write &amp; for '&')");
      el.attrs.push_back(std::move(a));
      k = ve + 1;
    }
  }

  // Decodes entities and normalises whitespace; returns the offset of a bad '&' if any.
  static std::optional<std::size_t> decode(std::string_view raw, XmlAttr& a) {
    a.value.reserve(raw.size());
    for (std::size_t i = 0; i < raw.size(); ++i) {
      const char c = raw[i];
      if (c != '&') {
        a.value += xml_space(c) ? ' ' : c;
        continue;
      }
      a.plain = false;
      const std::size_t semi = raw.find(';', i);
      if (semi == std::string_view::npos) return i;
      const std::string_view ent = raw.substr(i + 1, semi - i - 1);
      if (ent == "lt")
        a.value += '<';
      else if (ent == "gt")
        a.value += '>';
      else if (ent == "amp")
        a.value += '&';
      else if (ent == "quot")
        a.value += '"';
      else if (ent == "apos")
        a.value += '\'';
      else if (ent.size() >= 2 && ent[0] == '#') {
        const bool hex = ent[1] == 'x';
        const std::string_view digits = ent.substr(hex ? 2 : 1);
        unsigned long cp = 0;
        auto [p, ec] =
            std::from_chars(digits.data(), digits.data() + digits.size(), cp, hex ? 16 : 10);
        if (digits.empty() || ec != std::errc() || p != digits.data() + digits.size() || cp == 0 ||
            cp > 0x10FFFF)
          return i;
        append_utf8(a.value, cp);
      } else {
        return i;
      }
      i = semi;
    }
    return std::nullopt;
  }

  std::string where(std::size_t off) const {
    std::size_t line = 1, col = 1;
    for (std::size_t k = 0; k < off && k < s_.size(); ++k) {
      if (s_[k] == '\n')
        ++line, col = 1;
      else
        ++col;
    }
    return "line " + std::to_string(line) + ":" + std::to_string(col);
  }

  std::string_view s_;
  XmlDoc& doc_;
  std::vector<int> stack_;
};

// --------------------------------------------------------------------------- reporting

class Reporter {
 public:
  Reporter(std::string file, std::string_view text) : file_(std::move(file)), lines_(text) {}

  void at(std::size_t off, Kind k, std::string msg) {
    const auto [line, col] = lines_.at(off);
    out_.push_back(file_error(file_, k, std::move(msg), line, col));
  }
  int line_of(std::size_t off) const { return lines_.at(off).first; }
  bool empty() const { return out_.empty(); }

  std::vector<Diagnostic> take() {
    std::stable_sort(out_.begin(), out_.end(), [](const Diagnostic& a, const Diagnostic& b) {
      return std::pair(a.line, a.col) < std::pair(b.line, b.col);
    });
    return std::move(out_);
  }

 private:
  std::string file_;
  LineMap lines_;
  std::vector<Diagnostic> out_;
};

std::string squote(std::string_view s) {
  return "'" + std::string(s) + "'";
}

// ------------------------------------------------------------------------------ meshes

std::vector<std::string> split_path_list(const char* env) {
  std::vector<std::string> out;
  if (!env) return out;
  std::string_view s(env);
  while (!s.empty()) {
    const std::size_t c = s.find(':');
    const std::string_view part = s.substr(0, c);
    if (!part.empty()) out.emplace_back(part);
    if (c == std::string_view::npos) break;
    s.remove_prefix(c + 1);
  }
  return out;
}

fs::path absolute_normal(const fs::path& p) {
  std::error_code ec;
  fs::path a = fs::absolute(p, ec);
  return (ec ? p : a).lexically_normal();
}

std::vector<fs::path> package_roots(const fs::path& urdf_dir, const UrdfOptions& opts) {
  std::vector<fs::path> roots{urdf_dir.parent_path(), urdf_dir};
  for (const std::string& d : opts.search_path) roots.push_back(absolute_normal(d));
  for (const char* var : {"ASYMOV_PACKAGE_PATH", "ROS_PACKAGE_PATH"})
    for (const std::string& d : split_path_list(std::getenv(var)))
      roots.push_back(absolute_normal(d));
  return roots;
}

struct MeshPath {
  std::string path;                 ///< resolved file; empty when not found
  std::vector<std::string> looked;  ///< candidates tried, in order
  std::optional<std::pair<Kind, std::string>> error;
};

std::string strip_trailing_sep(std::string s) {
  while (s.size() > 1 && s.back() == '/') s.pop_back();
  return s;
}

MeshPath resolve_mesh(const std::string& uri, const fs::path& urdf_dir,
                      const std::vector<fs::path>& roots) {
  MeshPath r;
  std::vector<fs::path> cands;
  if (uri.starts_with("package://")) {
    const std::string rest = uri.substr(10);
    const std::size_t slash = rest.find('/');
    if (slash == 0 || slash == std::string::npos || slash + 1 == rest.size()) {
      r.error = {{Kind::Syntax,
                  "mesh URI " + squote(uri) + " is malformed; expected package://PACKAGE/PATH"}};
      return r;
    }
    const std::string pkg = rest.substr(0, slash), file = rest.substr(slash + 1);
    for (const fs::path& root : roots) {
      cands.push_back(root / pkg / file);
      // A root that is itself the package (e.g. the URDF sits in PACKAGE/urdf/).
      if (fs::path(strip_trailing_sep(root.string())).filename() == pkg)
        cands.push_back(root / file);
    }
  } else if (uri.starts_with("file://")) {
    const fs::path p = uri.substr(7);
    cands.push_back(p.is_absolute() ? p : urdf_dir / p);
  } else if (const std::size_t s = uri.find("://");
             s != std::string::npos && s > 0 &&
             std::all_of(uri.begin(), uri.begin() + s, [](unsigned char c) {
               return std::isalnum(c) || c == '+' || c == '-' || c == '.';
             })) {
    r.error = {{Kind::Unsupported, "mesh URI scheme " + squote(uri.substr(0, s)) +
                                       " is not supported; expected package://, file:// or a "
                                       "file path"}};
    return r;
  } else {
    const fs::path p = uri;
    cands.push_back(p.is_absolute() ? p : urdf_dir / p);
  }
  for (const fs::path& c : cands) {
    const std::string s = c.lexically_normal().string();
    if (std::find(r.looked.begin(), r.looked.end(), s) != r.looked.end()) continue;
    r.looked.push_back(s);
    std::error_code ec;
    if (fs::exists(s, ec)) {
      r.path = s;
      return r;
    }
  }
  return r;
}

// Resolves the mesh URIs of one URDF (see the header for the search order).
class MeshFinder {
 public:
  MeshFinder(const std::string& urdf_path, const UrdfOptions& opts)
      : dir_(absolute_normal(urdf_path).parent_path()), roots_(package_roots(dir_, opts)) {}

  /// The file `uri` names, or what is wrong (a message that starts with the mesh).
  std::variant<std::string, std::pair<Kind, std::string>> find(const std::string& uri) const {
    if (!is_supported_mesh(uri)) {
      const std::string ext = fs::path(uri).extension().string();
      return std::pair(Kind::Unsupported, "mesh " + squote(uri) + " has an unsupported format" +
                                              (ext.empty() ? "" : " " + squote(ext)) +
                                              "; expected .stl, .obj, .dae, .gltf, .glb or .ply");
    }
    MeshPath mp = resolve_mesh(uri, dir_, roots_);
    if (mp.error) return *mp.error;
    if (mp.path.empty()) {
      std::string looked;
      for (const std::string& p : mp.looked) looked += (looked.empty() ? "" : ", ") + p;
      return std::pair(Kind::Io, "mesh " + squote(uri) + " not found; looked for " + looked);
    }
    return std::move(mp.path);
  }

 private:
  fs::path dir_;
  std::vector<fs::path> roots_;
};

// ---------------------------------------------------------------- checks on the document
// Everything urdfdom would reject with a vague message or accept although we cannot use it
// is checked here, on the text, so that each error is located and all are reported at once.

enum class NumStatus { Ok, NotNumber, NotFinite, OutOfRange };

// Reads a number the way urdfdom's strToDouble does (a whole token, C locale), but tells
// non-finite and out-of-range values apart for the message.
NumStatus parse_number(std::string_view tok, double& v) {
  if (!tok.empty() && tok[0] == '+') {
    tok.remove_prefix(1);
    if (!tok.empty() && (tok[0] == '+' || tok[0] == '-')) return NumStatus::NotNumber;
  }
  if (tok.empty()) return NumStatus::NotNumber;
  const auto [p, ec] = std::from_chars(tok.data(), tok.data() + tok.size(), v);
  if (ec == std::errc::result_out_of_range) return NumStatus::OutOfRange;
  if (ec != std::errc() || p != tok.data() + tok.size()) return NumStatus::NotNumber;
  if (!std::isfinite(v)) return NumStatus::NotFinite;
  return NumStatus::Ok;
}

struct Token {
  std::string_view text;
  std::size_t pos;  ///< in the decoded value
};

std::vector<Token> split_spaces(std::string_view v) {
  std::vector<Token> out;
  std::size_t i = 0;
  while (i < v.size()) {
    while (i < v.size() && v[i] == ' ') ++i;
    const std::size_t b = i;
    while (i < v.size() && v[i] != ' ') ++i;
    if (i > b) out.push_back({v.substr(b, i - b), b});
  }
  return out;
}

class DocChecker {
 public:
  DocChecker(const XmlDoc& doc, Reporter& rep, const MeshFinder& meshes)
      : doc_(doc), rep_(rep), meshes_(meshes) {}

  void run() {
    const XmlElem& robot = doc_.elems[doc_.root];
    if (robot.tag != "robot") {
      rep_.at(robot.off, Kind::Syntax,
              "root element is <" + std::string(robot.tag) + ">; expected <robot name=\"...\">");
      return;
    }
    if (!robot.attr("name"))
      rep_.at(robot.off, Kind::Syntax, "<robot> has no name; expected <robot name=\"...\">");
    for (const XmlElem& e : doc_.elems)
      if (e.tag.starts_with("xacro:")) {
        rep_.at(e.off, Kind::Unsupported,
                "<" + std::string(e.tag) +
                    "> found: this is a xacro file; expected plain URDF (expand it first with "
                    "`xacro FILE > robot.urdf`)");
        return;
      }
    std::vector<const XmlElem*> joints;
    for (int c : robot.children) {
      const XmlElem& e = doc_.elems[c];
      if (e.tag == "link")
        add_named(e, "link", links_);
      else if (e.tag == "joint")
        joints.push_back(&e);
      else if (e.tag == "material")
        check_material(e, "material");
    }
    std::map<std::string, int> joint_names;
    for (const XmlElem* j : joints) add_named(*j, "joint", joint_names);
    for (const auto& [name, idx] : links_) check_link(doc_.elems[idx], name);
    for (const XmlElem* j : joints) check_joint(*j);
    if (!bad_reference_) check_tree();
  }

  /// Link and joint elements by name (first definition).
  const std::map<std::string, int>& links() const { return links_; }

 private:
  std::size_t elem_index(const XmlElem& e) const {
    return static_cast<std::size_t>(&e - doc_.elems.data());
  }

  void add_named(const XmlElem& e, const char* what, std::map<std::string, int>& into) {
    const XmlAttr* n = e.attr("name");
    if (!n || n->value.empty()) {
      rep_.at(e.off, Kind::Syntax,
              std::string("<") + what + "> has no name; expected <" + what + " name=\"...\">");
      return;
    }
    const auto [it, fresh] = into.emplace(n->value, static_cast<int>(elem_index(e)));
    if (!fresh)
      rep_.at(e.off, Kind::Syntax,
              std::string(what) + " " + squote(n->value) + " is defined twice (first at line " +
                  std::to_string(rep_.line_of(doc_.elems[it->second].off)) + "); expected unique " +
                  what + " names");
  }

  // Offset of character `pos` of a's decoded value (the value's start when entities moved it).
  static std::size_t value_pos(const XmlAttr& a, std::size_t pos) {
    return a.plain ? a.value_off + pos : a.value_off;
  }

  /// Checks attribute `name` of e as `count` finite numbers; fills v on success. A missing
  /// attribute is an error only when `required`.
  bool numbers(const std::string& ctx, const XmlElem& e, std::string_view name, std::size_t count,
               std::vector<double>* v = nullptr, bool required = false) {
    const XmlAttr* a = e.attr(name);
    const std::string what = ctx + ": <" + std::string(e.tag) + "> " + std::string(name);
    const std::string expected =
        count == 1 ? "expected a finite number" : "expected " + std::to_string(count) + " numbers";
    if (!a) {
      if (required)
        rep_.at(e.off, Kind::Syntax,
                ctx + ": <" + std::string(e.tag) + "> has no " + std::string(name) +
                    " attribute; " + expected);
      return false;
    }
    const std::vector<Token> toks = split_spaces(a->value);
    std::vector<double> vals;
    for (const Token& t : toks) {
      double x = 0;
      const NumStatus st = parse_number(t.text, x);
      if (st != NumStatus::Ok) {
        const char* why = st == NumStatus::NotFinite    ? " is not a finite number; "
                          : st == NumStatus::OutOfRange ? " is out of range; "
                                                        : " is not a number; ";
        rep_.at(value_pos(*a, t.pos), st == NumStatus::OutOfRange ? Kind::Limit : Kind::Syntax,
                what + ": " + squote(t.text) + why + expected +
                    (st == NumStatus::OutOfRange ? " within +-1e6 (the limit)" : ""));
        return false;
      }
      if (std::abs(x) > kMaxUrdfNumber) {  // the world loaders' limit (README "Limits")
        rep_.at(value_pos(*a, t.pos), Kind::Limit,
                what + ": " + squote(t.text) + " is beyond +-1e6 (the limit); " + expected +
                    " within +-1e6");
        return false;
      }
      vals.push_back(x);
    }
    if (vals.size() != count) {
      rep_.at(a->value_off, Kind::Syntax,
              what + " has " + std::to_string(vals.size()) + " number" +
                  (vals.size() == 1 ? "" : "s") + "; " + expected);
      return false;
    }
    if (v) *v = std::move(vals);
    return true;
  }

  // Non-negative sizes: zero-sized placeholder shapes occur in real robots and are harmless.
  void non_negative(const std::string& ctx, const XmlElem& e, std::string_view name,
                    std::size_t count, bool positive_hint) {
    std::vector<double> v;
    if (!numbers(ctx, e, name, count, &v, true)) return;
    const XmlAttr* a = e.attr(name);
    const std::vector<Token> toks = split_spaces(a->value);
    for (std::size_t i = 0; i < v.size(); ++i)
      if (v[i] < 0) {
        rep_.at(value_pos(*a, toks[i].pos), Kind::Syntax,
                ctx + ": <" + std::string(e.tag) + "> " + std::string(name) + " " +
                    squote(toks[i].text) + " is negative; expected " +
                    (positive_hint ? "sizes" : "a value") + " >= 0");
        return;
      }
  }

  void check_origin(const std::string& ctx, const XmlElem& parent) {
    if (const XmlElem* o = doc_.child(parent, "origin")) {
      numbers(ctx, *o, "xyz", 3);
      numbers(ctx, *o, "rpy", 3);
    }
  }

  void check_material(const XmlElem& m, const std::string& ctx_in) {
    const XmlAttr* n = m.attr("name");
    const std::string ctx = n ? ctx_in + " " + squote(n->value) : ctx_in;
    const XmlElem* c = doc_.child(m, "color");
    if (!c) return;
    std::vector<double> v;
    if (!numbers(ctx, *c, "rgba", 4, &v, true)) return;
    const XmlAttr* a = c->attr("rgba");
    const std::vector<Token> toks = split_spaces(a->value);
    for (std::size_t i = 0; i < 4; ++i)
      if (v[i] < 0 || v[i] > 1) {
        rep_.at(value_pos(*a, toks[i].pos), Kind::Syntax,
                ctx + ": <color> rgba " + squote(toks[i].text) +
                    " is outside [0, 1]; expected "
                    "4 numbers from 0 to 1");
        return;
      }
  }

  void check_link(const XmlElem& link, const std::string& name) {
    const std::string ctx = "link " + squote(name);
    for (int c : link.children) {
      const XmlElem& el = doc_.elems[c];
      if (el.tag != "visual" && el.tag != "collision") continue;
      check_origin(ctx, el);
      const std::string part = "<" + std::string(el.tag) + ">";
      const XmlElem* g = doc_.child(el, "geometry");
      if (!g) {
        rep_.at(el.off, Kind::Syntax,
                ctx + ": " + part +
                    " has no <geometry>; expected <geometry> with <box>, "
                    "<cylinder>, <sphere> or <mesh>");
        continue;
      }
      const XmlElem* s = doc_.first_child(*g);  // urdfdom reads the first one
      if (!s) {
        rep_.at(g->off, Kind::Syntax,
                ctx + ": empty <geometry>; expected <box>, <cylinder>, <sphere> or <mesh>");
        continue;
      }
      if (s->tag == "box") {
        non_negative(ctx, *s, "size", 3, true);
      } else if (s->tag == "cylinder") {
        non_negative(ctx, *s, "radius", 1, false);
        non_negative(ctx, *s, "length", 1, false);
      } else if (s->tag == "sphere") {
        non_negative(ctx, *s, "radius", 1, false);
      } else if (s->tag == "mesh") {
        const XmlAttr* f = s->attr("filename");
        if (!f || f->value.empty()) {
          rep_.at(s->off, Kind::Syntax,
                  ctx + ": <mesh> has no filename; expected <mesh filename=\"...\">");
        } else if (const auto found = meshes_.find(f->value); found.index() == 1) {
          const auto& [kind, msg] = std::get<1>(found);
          rep_.at(f->value_off, kind, ctx + ": " + msg);
        }
        numbers(ctx, *s, "scale", 3);
      } else {
        rep_.at(s->off, s->tag == "capsule" ? Kind::Unsupported : Kind::Syntax,
                ctx + ": geometry <" + std::string(s->tag) +
                    "> is not URDF 1.0; expected <box>, <cylinder>, <sphere> or <mesh>");
      }
      if (el.tag == "visual")
        if (const XmlElem* m = doc_.child(el, "material")) check_material(*m, ctx + ": material");
    }
  }

  // The <parent>/<child> link of a joint; returns its name when it names a defined link.
  std::optional<std::string> link_ref(const std::string& ctx, const XmlElem& j, const char* tag) {
    const XmlElem* r = doc_.child(j, tag);
    const XmlAttr* a = r ? r->attr("link") : nullptr;
    if (!a || a->value.empty()) {
      rep_.at(r ? r->off : j.off, Kind::Syntax,
              ctx + " has no " + tag + " link; expected <" + tag + " link=\"...\"/>");
      bad_reference_ = true;
      return std::nullopt;
    }
    if (!links_.count(a->value)) {
      std::string known;
      if (links_.size() <= 8) {
        for (const auto& [n, idx] : links_) known += (known.empty() ? "" : ", ") + squote(n);
        known = " (" + known + ")";
      }
      rep_.at(a->value_off, Kind::Syntax,
              ctx + ": " + tag + " link " + squote(a->value) +
                  " is not defined; expected the name of one of the robot's links" + known);
      bad_reference_ = true;
      return std::nullopt;
    }
    return a->value;
  }

  void check_joint(const XmlElem& j) {
    const XmlAttr* n = j.attr("name");
    if (!n || n->value.empty()) return;  // reported by add_named
    const std::string ctx = "joint " + squote(n->value);
    const XmlAttr* t = j.attr("type");
    bool movable = false, bounded = false;
    if (!t) {
      rep_.at(j.off, Kind::Syntax,
              ctx +
                  " has no type; expected type=\"revolute\", \"continuous\", \"prismatic\" or "
                  "\"fixed\"");
    } else if (t->value == "revolute" || t->value == "prismatic") {
      movable = bounded = true;
    } else if (t->value == "continuous") {
      movable = true;
    } else if (t->value == "floating" || t->value == "planar") {
      rep_.at(t->value_off, Kind::Unsupported,
              ctx + ": " + t->value +
                  " joints are not supported; expected revolute, continuous, prismatic or "
                  "fixed (a free or planar robot base is set by the robot's base type)");
    } else if (t->value != "fixed") {
      rep_.at(t->value_off, Kind::Syntax,
              ctx + ": unknown joint type " + squote(t->value) +
                  "; expected revolute, continuous, prismatic or fixed");
    }
    check_origin(ctx, j);
    if (movable)
      if (const XmlElem* ax = doc_.child(j, "axis")) {
        std::vector<double> v;
        if (numbers(ctx, *ax, "xyz", 3, &v, true) && v[0] == 0 && v[1] == 0 && v[2] == 0)
          rep_.at(ax->attr("xyz")->value_off, Kind::Syntax,
                  ctx + ": <axis> xyz is zero; expected a non-zero direction");
      }
    const XmlElem* lim = doc_.child(j, "limit");
    if (lim) {
      std::vector<double> lo{0}, hi{0};  // urdfdom's defaults when absent
      const bool ok_lo = !lim->attr("lower") || numbers(ctx, *lim, "lower", 1, &lo);
      const bool ok_hi = !lim->attr("upper") || numbers(ctx, *lim, "upper", 1, &hi);
      // URDF requires effort and velocity (urdfdom refuses a <limit> without them).
      numbers(ctx, *lim, "effort", 1, nullptr, true);
      numbers(ctx, *lim, "velocity", 1, nullptr, true);
      if (bounded && ok_lo && ok_hi && lo[0] > hi[0]) {
        const XmlAttr* la = lim->attr("lower");
        rep_.at(la ? la->value_off : lim->off, Kind::Syntax,
                ctx + ": limit lower " + fmt(lo[0]) + " is greater than upper " + fmt(hi[0]) +
                    "; expected lower <= upper");
      }
    } else if (bounded) {
      rep_.at(j.off, Kind::Syntax,
              ctx + " of type " + t->value +
                  " has no <limit>; expected <limit lower=\"...\" "
                  "upper=\"...\" effort=\"...\" velocity=\"...\"/>");
    }
    const auto parent = link_ref(ctx, j, "parent");
    const auto child = link_ref(ctx, j, "child");
    if (!parent || !child) return;
    if (*parent == *child) {
      rep_.at(doc_.child(j, "child")->off, Kind::Syntax,
              ctx + " joins link " + squote(*child) + " to itself; expected two different links");
      bad_reference_ = true;
      return;
    }
    const auto [it, fresh] = parent_joint_.emplace(*child, static_cast<int>(elem_index(j)));
    if (!fresh) {
      rep_.at(doc_.child(j, "child")->off, Kind::Syntax,
              "link " + squote(*child) + " is the child of two joints, " +
                  squote(doc_.elems[it->second].attr("name")->value) + " (line " +
                  std::to_string(rep_.line_of(doc_.elems[it->second].off)) + ") and " +
                  squote(n->value) + "; expected a tree (one parent joint per link)");
      bad_reference_ = true;
      return;
    }
    edges_[*parent].push_back(*child);
  }

  static std::string fmt(double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%g", v);
    return b;
  }

  // One root, every link reachable from it.
  void check_tree() {
    if (links_.empty()) {
      rep_.at(doc_.elems[doc_.root].off, Kind::Syntax,
              "the robot has no links; expected at least one <link name=\"...\">");
      return;
    }
    std::vector<std::pair<std::size_t, std::string>> roots;  // by position in the file
    for (const auto& [name, idx] : links_)
      if (!parent_joint_.count(name)) roots.emplace_back(doc_.elems[idx].off, name);
    std::sort(roots.begin(), roots.end());
    if (roots.empty()) {
      rep_.at(doc_.elems[doc_.root].off, Kind::Syntax,
              "no root link: every link is the child of a joint, so the joints form a cycle; "
              "expected a tree with one root link");
      return;
    }
    for (std::size_t r = 1; r < roots.size(); ++r)
      rep_.at(roots[r].first, Kind::Syntax,
              "link " + squote(roots[r].second) + " is not connected: neither it nor link " +
                  squote(roots[0].second) + " (line " +
                  std::to_string(rep_.line_of(roots[0].first)) +
                  ") is the child of a joint; expected a single tree with one root link");
    if (roots.size() > 1) return;
    std::set<std::string> seen{roots[0].second};
    std::vector<std::string> todo{roots[0].second};
    while (!todo.empty()) {
      const std::string l = std::move(todo.back());
      todo.pop_back();
      for (const std::string& c : edges_[l])
        if (seen.insert(c).second) todo.push_back(c);
    }
    for (const auto& [name, joint] : parent_joint_)
      if (!seen.count(name))
        rep_.at(doc_.elems[joint].off, Kind::Syntax,
                "joint " + squote(doc_.elems[joint].attr("name")->value) +
                    " is part of a cycle: its child link " + squote(name) +
                    " is not reachable from the root link " + squote(roots[0].second) +
                    "; expected a tree");
  }

  const XmlDoc& doc_;
  Reporter& rep_;
  const MeshFinder& meshes_;
  std::map<std::string, int> links_;
  std::map<std::string, int> parent_joint_;  // child link -> its joint element
  std::map<std::string, std::vector<std::string>> edges_;
  bool bad_reference_ = false;
};

// ------------------------------------------------------------------------------ urdfdom

// Collects urdfdom's error messages while installed (see run_urdfdom).
class CaptureHandler final : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level < console_bridge::CONSOLE_BRIDGE_LOG_ERROR) return;
    std::lock_guard<std::mutex> lock(mu_);
    messages_.push_back(text);
  }
  std::vector<std::string> take() {
    std::lock_guard<std::mutex> lock(mu_);
    return std::exchange(messages_, {});
  }

 private:
  std::mutex mu_;
  std::vector<std::string> messages_;
};

struct UrdfdomResult {
  urdf::ModelInterfaceSharedPtr model;
  std::vector<std::string> errors;  ///< what urdfdom logged at error level, in order
};

// console_bridge's handler and level are process-wide. This is the only place in aSyMov that
// touches them: the first call sets the level to NONE for good (urdfdom's chatter never
// reaches the terminal), and each parse, under one mutex, installs a capturing handler at
// level ERROR and then puts the previous handler and level back. A message another thread
// logs through console_bridge meanwhile lands in the capture and is not printed.
UrdfdomResult run_urdfdom(const std::string& xml) {
  static std::once_flag silenced;
  std::call_once(silenced,
                 [] { console_bridge::setLogLevel(console_bridge::CONSOLE_BRIDGE_LOG_NONE); });
  static std::mutex mu;
  // Never destroyed: console_bridge keeps it as its "previous" handler after we restore.
  static CaptureHandler* const capture = new CaptureHandler;
  std::lock_guard<std::mutex> lock(mu);
  UrdfdomResult r;
  console_bridge::OutputHandler* const previous = console_bridge::getOutputHandler();
  const console_bridge::LogLevel level = console_bridge::getLogLevel();
  capture->take();
  console_bridge::useOutputHandler(capture);
  console_bridge::setLogLevel(console_bridge::CONSOLE_BRIDGE_LOG_ERROR);
  try {
    r.model = urdf::parseURDF(xml);
  } catch (const std::exception& e) {
    r.model.reset();
    r.errors.push_back(std::string("exception: ") + e.what());
  } catch (...) {
    r.model.reset();
    r.errors.push_back("unknown exception");
  }
  console_bridge::setLogLevel(level);
  console_bridge::useOutputHandler(previous);
  std::vector<std::string> logged = capture->take();
  logged.insert(logged.end(), r.errors.begin(), r.errors.end());
  r.errors = std::move(logged);
  return r;
}

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}

// Places urdfdom's complaint: the first link / joint / material its messages name (as
// "joint [j]" or "link 'l'"), refined to the attribute whose value a message quotes in
// [...] or (...); else the <robot> element.
Diagnostic locate_urdfdom_failure(const std::vector<std::string>& errors, const XmlDoc& doc,
                                  Reporter& rep) {
  const XmlElem& robot = doc.elems[doc.root];
  const XmlElem* target = nullptr;
  std::vector<std::string> values;
  std::string joined;
  for (const std::string& raw : errors) {
    std::string m = raw;
    if (m.starts_with("urdfdom: ")) m.erase(0, 9);
    if (joined.find(m) == std::string::npos) joined += (joined.empty() ? "" : "; ") + m;
    const std::string lm = lower(m);
    std::size_t best = std::string::npos;
    const XmlElem* found = nullptr;
    for (const char* key : {"joint", "link", "material"}) {
      for (std::size_t p = lm.find(key); p != std::string::npos; p = lm.find(key, p + 1)) {
        std::size_t q = p + std::strlen(key);
        if (q < m.size() && m[q] == ' ') ++q;
        if (q >= m.size() || (m[q] != '[' && m[q] != '\'')) continue;
        const char close = m[q] == '[' ? ']' : '\'';
        const std::size_t e = m.find(close, q + 1);
        if (e == std::string::npos) continue;
        const std::string name = m.substr(q + 1, e - q - 1);
        for (int c : robot.children) {
          const XmlElem& el = doc.elems[c];
          const XmlAttr* n = el.attr("name");
          if (el.tag == key && n && n->value == name && p < best) {
            best = p;
            found = &el;
            break;
          }
        }
      }
    }
    if (!target && found) target = found;
    for (std::size_t p = 0; p < m.size(); ++p) {
      if (m[p] != '[' && m[p] != '(') continue;
      const std::size_t e = m.find(m[p] == '[' ? ']' : ')', p + 1);
      if (e == std::string::npos) break;
      values.push_back(m.substr(p + 1, e - p - 1));
      p = e;
    }
  }
  if (joined.empty()) joined = "no reason given";
  std::size_t off = target ? target->off : robot.off;
  if (target) {
    // The offending value inside the element, when a message quotes it ([nan], (abc)).
    const std::size_t ti = static_cast<std::size_t>(target - doc.elems.data());
    std::optional<std::size_t> hit;
    for (const std::string& v : values) {
      if (v.empty()) continue;
      std::vector<std::size_t> todo{ti};
      while (!todo.empty() && !hit) {
        const std::size_t ei = todo.back();
        todo.pop_back();
        const XmlElem& el = doc.elems[ei];
        for (const XmlAttr& a : el.attrs)
          if (a.value == v && !(ei == ti && a.name == "name")) {
            hit = a.value_off;
            break;
          }
        for (auto it = el.children.rbegin(); it != el.children.rend(); ++it)
          todo.push_back(static_cast<std::size_t>(*it));
      }
      if (hit) break;
    }
    if (hit) off = *hit;
  } else if (const XmlAttr* v = robot.attr("version");
             v && lower(joined).find("version") != std::string::npos) {
    off = v->value_off;
  }
  rep.at(off, Kind::Syntax, "urdfdom rejects the robot: " + joined);
  return rep.take().front();
}

// ---------------------------------------------------------------------------- building

Pose to_pose(const urdf::Pose& p) {
  Pose out = Pose::Identity();
  out.translation() = Eigen::Vector3d(p.position.x, p.position.y, p.position.z);
  out.linear() = Eigen::Quaterniond(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z)
                     .normalized()
                     .toRotationMatrix();
  return out;
}

class Builder {
 public:
  Builder(const urdf::ModelInterface& model, const XmlDoc& doc,
          const std::map<std::string, int>& link_elems, Reporter& rep, const MeshFinder& finder,
          MeshCache& meshes)
      : model_(model),
        doc_(doc),
        link_elems_(link_elems),
        rep_(rep),
        finder_(finder),
        meshes_(meshes) {}

  Robot build(BaseType base) {
    Robot robot;
    robot.name = model_.getName();
    robot.base = base;
    const urdf::LinkConstSharedPtr root = model_.getRoot();
    if (!root) {
      rep_.at(doc_.elems[doc_.root].off, Kind::Syntax, "urdfdom found no root link");
      return robot;
    }
    // Depth-first from the root, each link's children in joint-name order (urdfdom's own
    // order: its joints live in a std::map), so that a joint's parent precedes its child.
    std::map<std::string, int> index;
    std::vector<urdf::LinkConstSharedPtr> todo{root};
    while (!todo.empty()) {
      const urdf::LinkConstSharedPtr l = todo.back();
      todo.pop_back();
      if (index.count(l->name)) continue;  // the document checks rule this out
      const int li = static_cast<int>(robot.links.size());
      index.emplace(l->name, li);
      robot.links.push_back(make_link(*l));
      if (li > 0) robot.joints.push_back(make_joint(*l->parent_joint, index, li));
      std::vector<urdf::JointSharedPtr> kids = l->child_joints;
      std::sort(kids.begin(), kids.end(),
                [](const auto& a, const auto& b) { return a->name > b->name; });
      for (const auto& j : kids)
        if (auto c = model_.getLink(j->child_link_name)) todo.push_back(c);
    }
    return robot;
  }

 private:
  const XmlElem* link_elem(const std::string& name) const {
    const auto it = link_elems_.find(name);
    return it == link_elems_.end() ? nullptr : &doc_.elems[it->second];
  }

  Joint make_joint(const urdf::Joint& uj, const std::map<std::string, int>& index, int child) {
    Joint j;
    j.name = uj.name;
    j.parent = index.at(uj.parent_link_name);
    j.child = child;
    j.origin = to_pose(uj.parent_to_joint_origin_transform);
    switch (uj.type) {
      case urdf::Joint::REVOLUTE:
      case urdf::Joint::PRISMATIC:
        j.type = uj.type == urdf::Joint::REVOLUTE ? JointType::Revolute : JointType::Prismatic;
        if (uj.limits) j.lower = uj.limits->lower, j.upper = uj.limits->upper;
        break;
      case urdf::Joint::CONTINUOUS:
        j.type = JointType::Revolute;
        j.lower = -kPi;
        j.upper = kPi;
        break;
      default:
        j.type = JointType::Fixed;
        break;
    }
    if (j.type != JointType::Fixed) {
      const Eigen::Vector3d a(uj.axis.x, uj.axis.y, uj.axis.z);
      if (a.norm() > 0) j.axis = a.normalized();
    }
    return j;
  }

  Link make_link(const urdf::Link& ul) {
    Link l;
    l.name = ul.name;
    const XmlElem* el = link_elem(ul.name);
    for (std::size_t i = 0; i < ul.collision_array.size(); ++i) {
      const auto& c = ul.collision_array[i];
      if (!c) continue;
      if (auto g =
              make_geom(c->geometry, c->origin, el ? doc_.child(*el, "collision", i) : el, ul.name))
        l.collision.push_back(std::move(*g));
    }
    for (std::size_t i = 0; i < ul.visual_array.size(); ++i) {
      const auto& v = ul.visual_array[i];
      if (!v) continue;
      auto g = make_geom(v->geometry, v->origin, el ? doc_.child(*el, "visual", i) : el, ul.name);
      if (!g) continue;
      // A texture-only material leaves urdfdom's default black: keep our grey then.
      if (const auto& m = v->material) {
        const urdf::Color& c = m->color;
        const bool black = c.r == 0 && c.g == 0 && c.b == 0 && c.a == 1;
        if (m->texture_filename.empty() || !black) g->color = Rgba{c.r, c.g, c.b, c.a};
      }
      l.visual.push_back(std::move(*g));
    }
    return l;
  }

  std::optional<Geom> make_geom(const urdf::GeometrySharedPtr& ug, const urdf::Pose& origin,
                                const XmlElem* part, const std::string& link) {
    const XmlElem* geom = part ? doc_.child(*part, "geometry") : nullptr;
    const XmlElem* shape = geom ? doc_.first_child(*geom) : nullptr;
    const std::size_t off = shape ? shape->off : part ? part->off : doc_.elems[doc_.root].off;
    if (!ug) {
      rep_.at(off, Kind::Syntax, "link " + squote(link) + ": urdfdom kept no geometry here");
      return std::nullopt;
    }
    Geom g;
    g.origin = to_pose(origin);
    switch (ug->type) {
      case urdf::Geometry::BOX: {
        const auto& b = static_cast<const urdf::Box&>(*ug);
        g.shape = Box{Eigen::Vector3d(b.dim.x, b.dim.y, b.dim.z)};
        break;
      }
      case urdf::Geometry::CYLINDER: {
        const auto& c = static_cast<const urdf::Cylinder&>(*ug);
        g.shape = Cylinder{c.radius, c.length};
        break;
      }
      case urdf::Geometry::SPHERE:
        g.shape = Sphere{static_cast<const urdf::Sphere&>(*ug).radius};
        break;
      case urdf::Geometry::MESH: {
        const auto& m = static_cast<const urdf::Mesh&>(*ug);
        const XmlAttr* fa = shape ? shape->attr("filename") : nullptr;
        auto mesh = load(m.filename, fa ? fa->value_off : off, link);
        if (!mesh) return std::nullopt;
        g.shape = Mesh{std::move(mesh), Eigen::Vector3d(m.scale.x, m.scale.y, m.scale.z)};
        break;
      }
    }
    return g;
  }

  std::shared_ptr<const TriMesh> load(const std::string& uri, std::size_t off,
                                      const std::string& link) {
    const std::string ctx = "link " + squote(link) + ": ";
    auto found = finder_.find(uri);
    if (auto* e = std::get_if<1>(&found)) {  // the document checks report these first
      rep_.at(off, e->first, ctx + e->second);
      return nullptr;
    }
    auto r = meshes_.get(std::get<0>(found));
    if (auto* d = std::get_if<Diagnostic>(&r)) {
      rep_.at(off, d->kind, ctx + "mesh " + squote(uri) + " cannot be loaded: " + d->str());
      return nullptr;
    }
    return std::get<std::shared_ptr<const TriMesh>>(std::move(r));
  }

  const urdf::ModelInterface& model_;
  const XmlDoc& doc_;
  const std::map<std::string, int>& link_elems_;
  Reporter& rep_;
  const MeshFinder& finder_;
  MeshCache& meshes_;
};

// urdfdom's links own their children through shared_ptr: releasing a long chain would
// recurse once per link. Cutting those edges first keeps the release flat.
void release_flat(urdf::ModelInterfaceSharedPtr& model) {
  if (!model) return;
  for (auto& [name, link] : model->links_)
    if (link) link->child_links.clear();
  model.reset();
}

}  // namespace

std::variant<Robot, std::vector<Diagnostic>> load_urdf(const std::string& path,
                                                       const UrdfOptions& opts, MeshCache& meshes) {
  try {
    auto read = read_text(path);
    if (auto* d = std::get_if<Diagnostic>(&read)) return std::vector<Diagnostic>{*d};
    std::string text = std::get<std::string>(std::move(read));
    Reporter rep(path, text);

    XmlDoc doc;
    if (auto e = XmlScanner(text, doc).run()) {
      rep.at(e->off, e->kind, std::move(e->message));
      return rep.take();
    }
    const MeshFinder finder(path, opts);
    DocChecker checker(doc, rep, finder);
    checker.run();
    if (!rep.empty()) return rep.take();

    // Hand urdfdom the text with attribute whitespace normalised as XML prescribes: TinyXML
    // does not, and urdfdom splits numbers at spaces only. Offsets are unchanged.
    for (const XmlElem& el : doc.elems)
      for (const XmlAttr& a : el.attrs)
        if (a.plain)
          for (std::size_t i = 0; i < a.value.size(); ++i) text[a.value_off + i] = a.value[i];

    UrdfdomResult parsed = run_urdfdom(text);
    // urdfdom drops some broken elements (a cylinder without a length, a bad colour) with
    // an error message but still returns a model: any error message is a failure.
    if (!parsed.model || !parsed.errors.empty()) {
      Diagnostic d = locate_urdfdom_failure(parsed.errors, doc, rep);
      release_flat(parsed.model);
      return std::vector<Diagnostic>{std::move(d)};
    }
    Robot robot =
        Builder(*parsed.model, doc, checker.links(), rep, finder, meshes).build(opts.base);
    release_flat(parsed.model);
    if (!rep.empty()) return rep.take();
    return robot;
  } catch (const std::exception& e) {
    return std::vector<Diagnostic>{
        file_error(path, Kind::Syntax, std::string("internal error reading URDF: ") + e.what())};
  }
}

}  // namespace asymov::world
