#include "plugins/mujoco/mjcf_includes.h"

#include <strings.h>
#include <tinyxml2.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <optional>
#include <regex>
#include <stdexcept>
#include <unordered_map>
#include <vector>

#include "plugins/base/field_error.h"

namespace gymsim {
namespace {

namespace fs = std::filesystem;
using tinyxml2::XMLDocument;
using tinyxml2::XMLElement;
using tinyxml2::XMLNode;

// an MJCF document with its includes replaced by what they include
struct Expanded {
  XMLDocument doc;
  std::unordered_map<const XMLElement*, MjcfOrigin> origin;
};

// why `file` cannot be read as a model: "" if it can, and the errno of why in `code`
std::string unreadable(const fs::path& file, int& code) {
  std::error_code ec;
  const fs::file_status status = fs::status(file, ec);
  code = 0;
  if (!fs::exists(status)) return code = ENOENT, "no such file";
  if (fs::is_directory(status)) return code = EISDIR, "is a directory";
  if (!fs::is_regular_file(status)) return "not a regular file";
  std::FILE* f = std::fopen(file.c_str(), "rb");
  if (!f) return code = errno, std::string("cannot read: ") + std::strerror(code);
  std::fclose(f);
  return "";
}

bool named(const XMLElement* e, const char* name) { return strcasecmp(e->Name(), name) == 0; }

// the byte offset of the first NUL in the file's first 64 KiB, or -1: text files hold none
long first_nul(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::vector<char> head(1 << 16);
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  const auto end = head.begin() + in.gcount();
  const auto nul = std::find(head.begin(), end, '\0');
  return nul == end ? -1 : static_cast<long>(nul - head.begin());
}

// parses `file`; "" or "FILE line N: what tinyxml2 says" (or that it is no text at all)
std::string parse(XMLDocument& doc, const fs::path& file) {
  if (doc.LoadFile(file.c_str()) == tinyxml2::XML_SUCCESS) return "";
  if (const long nul = first_nul(file); nul >= 0)
    return file.string() + ": not an XML file (binary data: a zero byte at offset " +
           std::to_string(nul) + ")";
  // ErrorStr() is "Error=NAME ErrorID=.. (..) Line number=N[: detail]"
  const std::string all = doc.ErrorStr();
  const auto detail = all.find(": ");
  return file.string() + " line " + std::to_string(doc.ErrorLineNum()) + ": " + doc.ErrorName() +
         (detail == std::string::npos ? "" : ", " + all.substr(detail + 2));
}

// notes that `copy` and its descendants come from `file`, at the lines of `source`
void note(Expanded& e, const XMLElement* source, const XMLElement* copy, const fs::path& file) {
  e.origin[copy] = {file, source->GetLineNum()};
  const XMLElement* s = source->FirstChildElement();
  const XMLElement* c = copy->FirstChildElement();
  for (; s && c; s = s->NextSiblingElement(), c = c->NextSiblingElement()) note(e, s, c, file);
}

void visit(Expanded& e, XMLElement* first, const XMLElement* stop, std::vector<fs::path>& chain);

// the file `include` names, relative to `from` (the file holding it); checked to exist and
// not to be one of `chain`, the files being expanded
fs::path included_file(const XMLElement* include, const std::vector<fs::path>& chain,
                       std::string& where) {
  const fs::path& from = chain.back();
  const char* name = include->Attribute("file");
  if (!name) {
    throw std::runtime_error("include without a file attribute (from " + from.string() + " line " +
                             std::to_string(include->GetLineNum()) + ")");
  }
  where = "include " + std::string(name) + " (from " + from.string() + ")";
  if (!include->NoChildren())
    throw std::runtime_error(where + ": an include element cannot have children");
  const fs::path file = (from.parent_path() / name).lexically_normal();
  int code = 0;
  if (const std::string why = unreadable(file, code); !why.empty())
    throw FileError(where + ": " + why, code);
  std::error_code ec;
  for (auto f = chain.begin(); f != chain.end(); ++f) {
    if (!fs::equivalent(*f, file, ec)) continue;
    std::string cycle;
    for (auto g = f; g != chain.end(); ++g) cycle += g->string() + " -> ";
    throw std::runtime_error(where + ": include cycle " + cycle + file.string());
  }
  return file;
}

// Replaces `include` by the children of the root of the file it names, then expands those.
void splice(Expanded& e, XMLElement* include, std::vector<fs::path>& chain) {
  std::string where;
  const fs::path file = included_file(include, chain, where);
  XMLDocument doc;
  if (const std::string error = parse(doc, file); !error.empty()) {
    throw std::runtime_error(where + ": " + error);
  }
  const XMLElement* root = doc.RootElement();
  if (!named(root, "mujoco")) {
    throw std::runtime_error(where + ": the root element is <" + root->Name() + ">, not <mujoco>");
  }
  XMLNode* parent = include->Parent();
  const XMLElement* stop = include->NextSiblingElement();
  XMLNode* after = include;
  for (const XMLElement* c = root->FirstChildElement(); c; c = c->NextSiblingElement()) {
    after = parent->InsertAfterChild(after, c->DeepClone(&e.doc));
    note(e, c, after->ToElement(), file);
  }
  XMLElement* first = include->NextSiblingElement();
  parent->DeleteChild(include);
  chain.push_back(file);
  visit(e, first, stop, chain);
  chain.pop_back();
}

// expands the includes among the siblings [first, stop) and below them
void visit(Expanded& e, XMLElement* first, const XMLElement* stop, std::vector<fs::path>& chain) {
  for (XMLElement* c = first; c && c != stop;) {
    XMLElement* next = c->NextSiblingElement();
    if (named(c, "include")) {
      splice(e, c, chain);
    } else {
      visit(e, c->FirstChildElement(), nullptr, chain);
    }
    c = next;
  }
}

// MuJoCo 2.2's asset directories: the last meshdir/texturedir given wins, and strippath keeps
// only file names. A relative directory is taken relative to the file holding its compiler.
struct AssetDirs {
  std::optional<fs::path> mesh, texture;
  bool strip = false;
};

// the asset directories of `e`, dropped from its compiler elements
AssetDirs take_asset_dirs(Expanded& e) {
  AssetDirs dirs;
  XMLElement* root = e.doc.RootElement();
  for (XMLElement* c = root->FirstChildElement("compiler"); c;
       c = c->NextSiblingElement("compiler")) {
    const fs::path base = e.origin[c].file.parent_path();
    const auto take = [&](const char* attr, std::optional<fs::path>& dir) {
      if (const char* d = c->Attribute(attr)) dir = base / d;
      c->DeleteAttribute(attr);
    };
    take("meshdir", dirs.mesh);
    take("texturedir", dirs.texture);
    const char* strip = c->Attribute("strippath");
    if (strip && std::strcmp(strip, "false") == 0) dirs.strip = false;
    if (strip && std::strcmp(strip, "true") == 0) {
      dirs.strip = true;
      c->SetAttribute("strippath", "false");  // the paths below are already stripped
    }
  }
  return dirs;
}

// writes the attribute `attr` of `el` as the absolute path MuJoCo 2.2 would open, as meant in
// the file holding `el`: absolute as it is, else under `dir` or that file's directory
void resolve(Expanded& e, XMLElement* el, const char* attr, const std::optional<fs::path>& dir,
             bool strip) {
  const char* value = el->Attribute(attr);
  if (!value || !*value) return;
  fs::path file = strip ? fs::path(value).filename() : fs::path(value);
  if (file.is_relative()) file = (dir ? *dir : e.origin[el].file.parent_path()) / file;
  el->SetAttribute(attr, file.lexically_normal().c_str());
}

void resolve_below(Expanded& e, XMLElement* parent, const AssetDirs& dirs) {
  for (XMLElement* el = parent->FirstChildElement(); el; el = el->NextSiblingElement()) {
    const std::string name = el->Name();
    if (name == "mesh" || name == "hfield" || name == "skin") {
      resolve(e, el, "file", dirs.mesh, dirs.strip);
    } else if (name == "texture") {
      for (const char* attr :
           {"file", "fileright", "fileleft", "fileup", "filedown", "filefront", "fileback"}) {
        resolve(e, el, attr, dirs.texture, dirs.strip);
      }
    }
    resolve_below(e, el, dirs);
  }
}

// pairs the elements of `e` (a) with those of its printed text parsed again (b)
void map_lines(const Expanded& e, const XMLElement* a, const XMLElement* b,
               std::map<int, MjcfOrigin>& lines) {
  const auto o = e.origin.find(a);
  if (o != e.origin.end()) lines.emplace(b->GetLineNum(), o->second);
  a = a->FirstChildElement();
  b = b->FirstChildElement();
  for (; a && b; a = a->NextSiblingElement(), b = b->NextSiblingElement())
    map_lines(e, a, b, lines);
}

// the expanded document as text; `lines` maps its lines to where they were written
std::string print(const Expanded& e, std::map<int, MjcfOrigin>& lines) {
  tinyxml2::XMLPrinter printer;
  e.doc.Print(&printer);
  const std::string text = printer.CStr();
  XMLDocument again;
  again.Parse(text.c_str(), text.size());
  map_lines(e, e.doc.RootElement(), again.RootElement(), lines);
  return text;
}

// MuJoCo's "line N" / "line = N" of the printed text, told as the line of the file written
std::string locate_lines(const std::string& message, const std::map<int, MjcfOrigin>& lines,
                         const fs::path& top) {
  static const std::regex line(R"(\bline( =)? (\d+))");
  std::string out;
  auto rest = message.cbegin();
  for (std::sregex_iterator i(message.begin(), message.end(), line), end; i != end; ++i) {
    out.append(rest, (*i)[0].first);
    rest = (*i)[0].second;
    const auto o = lines.find(std::stoi((*i)[2].str()));
    if (o == lines.end()) {
      out += i->str();
      continue;
    }
    out += "line" + (*i)[1].str() + " " + std::to_string(o->second.line);
    if (o->second.file != top) out += " of " + o->second.file.string();
  }
  return out.append(rest, message.cend());
}

}  // namespace

std::string ExpandedMjcf::locate(const std::string& message) const {
  return locate_lines(message, lines, top);
}

ExpandedMjcf expand_mjcf(const std::string& path) {
  int code = 0;
  if (const std::string why = unreadable(path, code); !why.empty())
    throw FileError("cannot load " + path + ": " + why, code);
  ExpandedMjcf out;
  out.top = fs::absolute(path).lexically_normal();
  Expanded e;
  if (const std::string error = parse(e.doc, out.top); !error.empty()) {
    throw std::runtime_error("cannot load " + path + ": " + error);
  }
  XMLElement* root = e.doc.RootElement();
  if (!named(root, "mujoco")) {
    out.mjcf = false;
    return out;
  }
  try {
    note(e, root, root, out.top);
    std::vector<fs::path> chain{out.top};
    visit(e, root->FirstChildElement(), nullptr, chain);
    resolve_below(e, root, take_asset_dirs(e));
    out.xml = print(e, out.lines);
  } catch (const std::runtime_error& error) {
    throw std::runtime_error("cannot load " + path + ": " + error.what());
  }
  return out;
}

}  // namespace gymsim
