#include "plugins/mujoco/mujoco_handles.h"

#include <strings.h>
#include <tinyxml2.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <map>
#include <mutex>
#include <optional>
#include <regex>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <vector>

#include "plugins/base/field_error.h"

namespace gymsim {
namespace {

namespace fs = std::filesystem;
using tinyxml2::XMLDocument;
using tinyxml2::XMLElement;
using tinyxml2::XMLNode;

// MuJoCo's messages span lines ("Error: ...\nObject name = ..."); fold them.
std::string one_line(std::string s) {
  while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
  for (char& c : s) {
    if (c == '\n') c = ';';
  }
  if (s.rfind("Error: ", 0) == 0) s.erase(0, 7);
  return s;
}

// MuJoCo's error handler must not return (its caller goes on with bad state): it throws, and
// the exception unwinds through MuJoCo's C frames (built with unwind tables, as Debian builds
// it; tests/bad_input_test.cc checks it). The mjData it was working on is left to its owner to
// delete, never to be stepped again.
void on_mujoco_error(const char* msg) { throw MujocoError("mujoco error: " + one_line(msg)); }

thread_local std::string last_warning;

// warnings (an unstable simulation, say) are kept, not printed: the Simulator
// turns the condition into its own one-line message and status
void on_mujoco_warning(const char* msg) { last_warning = one_line(msg); }

// MJCF text => model through a one-file VFS (MuJoCo 2.2 loads from files or a VFS): no temp
// file, and MuJoCo's model directory is empty. nullptr and `error` if MuJoCo refuses it.
ModelPtr compile(const std::string& xml, const std::string& label, std::string& error) {
  struct VfsDeleter {
    void operator()(mjVFS* v) const {
      mj_deleteVFS(v);
      delete v;
    }
  };
  std::unique_ptr<mjVFS, VfsDeleter> vfs(new mjVFS);
  mj_defaultVFS(vfs.get());
  const std::string name = "gymsim_string_model.xml";
  if (mj_makeEmptyFileVFS(vfs.get(), name.c_str(), static_cast<int>(xml.size())) != 0) {
    throw std::runtime_error("cannot load " + label + ": VFS is full");
  }
  const int i = mj_findFileVFS(vfs.get(), name.c_str());
  std::copy(xml.begin(), xml.end(), static_cast<char*>(vfs->filedata[i]));
  std::array<char, 1024> buffer{};
  last_warning.clear();
  ModelPtr m(mj_loadXML(name.c_str(), vfs.get(), buffer.data(), static_cast<int>(buffer.size())));
  if (!m) error = buffer.data();
  // MuJoCo 2.2 warns of a NaN in the XML and reads some of them (a body pos) as 0
  if (m && last_warning.find("NaN") != std::string::npos) {
    error = "it contains a NaN (MuJoCo would read some as 0)";
    m.reset();
  }
  return m;
}

//---- includes and asset files, taken relative to the file that holds them

// where an element of the expanded document was written
struct Origin {
  fs::path file;
  int line = 0;
};

// an MJCF document with its includes replaced by what they include
struct Expanded {
  XMLDocument doc;
  std::unordered_map<const XMLElement*, Origin> origin;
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

// parses `file`; "" or "FILE line N: what tinyxml2 says"
std::string parse(XMLDocument& doc, const fs::path& file) {
  if (doc.LoadFile(file.c_str()) == tinyxml2::XML_SUCCESS) return "";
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
               std::map<int, Origin>& lines) {
  const auto o = e.origin.find(a);
  if (o != e.origin.end()) lines.emplace(b->GetLineNum(), o->second);
  a = a->FirstChildElement();
  b = b->FirstChildElement();
  for (; a && b; a = a->NextSiblingElement(), b = b->NextSiblingElement())
    map_lines(e, a, b, lines);
}

// the expanded document as text; `lines` maps its lines to where they were written
std::string print(const Expanded& e, std::map<int, Origin>& lines) {
  tinyxml2::XMLPrinter printer;
  e.doc.Print(&printer);
  const std::string text = printer.CStr();
  XMLDocument again;
  again.Parse(text.c_str(), text.size());
  map_lines(e, e.doc.RootElement(), again.RootElement(), lines);
  return text;
}

// MuJoCo's "line N" / "line = N" of the printed text, told as the line of the file written
std::string locate(const std::string& message, const std::map<int, Origin>& lines,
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

// files MuJoCo reads as they are (URDF): MuJoCo resolves their paths
ModelPtr load_file(const std::string& path) {
  std::array<char, 1024> error{};
  ModelPtr m(mj_loadXML(path.c_str(), nullptr, error.data(), static_cast<int>(error.size())));
  if (!m) throw std::runtime_error("cannot load " + path + ": " + one_line(error.data()));
  return m;
}

}  // namespace

std::string last_mujoco_warning() { return last_warning; }

void install_mujoco_handlers() {
  static std::once_flag once;
  std::call_once(once, [] {
    mju_user_error = on_mujoco_error;
    mju_user_warning = on_mujoco_warning;
  });
}

ModelPtr load_model(const std::string& path) {
  install_mujoco_handlers();
  int code = 0;
  if (const std::string why = unreadable(path, code); !why.empty())
    throw FileError("cannot load " + path + ": " + why, code);
  const fs::path top = fs::absolute(path).lexically_normal();
  Expanded e;
  if (const std::string error = parse(e.doc, top); !error.empty()) {
    throw std::runtime_error("cannot load " + path + ": " + error);
  }
  XMLElement* root = e.doc.RootElement();
  if (!named(root, "mujoco")) return load_file(path);
  std::map<int, Origin> lines;
  std::string xml;
  try {
    note(e, root, root, top);
    std::vector<fs::path> chain{top};
    visit(e, root->FirstChildElement(), nullptr, chain);
    resolve_below(e, root, take_asset_dirs(e));
    xml = print(e, lines);
  } catch (const std::runtime_error& error) {
    throw std::runtime_error("cannot load " + path + ": " + error.what());
  }
  std::string error;
  ModelPtr m = compile(xml, path, error);
  if (!m)
    throw std::runtime_error("cannot load " + path + ": " + locate(one_line(error), lines, top));
  return m;
}

ModelPtr load_model_from_string(const std::string& xml, const std::string& label) {
  install_mujoco_handlers();
  std::string error;
  ModelPtr m = compile(xml, label, error);
  if (!m) throw std::runtime_error("cannot load " + label + ": " + one_line(error));
  return m;
}

ModelPtr copy_model(const mjModel* m) {
  ModelPtr copy(mj_copyModel(nullptr, m));
  if (!copy) throw std::runtime_error("cannot copy model");
  return copy;
}

DataPtr make_data(const mjModel* m) {
  DataPtr d(mj_makeData(m));
  if (!d) throw std::runtime_error("cannot allocate mjData");
  return d;
}

}  // namespace gymsim
