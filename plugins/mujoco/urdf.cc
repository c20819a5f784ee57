#include "plugins/mujoco/urdf.h"

#include <mujoco/mujoco.h>
#include <tinyxml2.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <filesystem>
#include <fstream>
#include <memory>
#include <mutex>
#include <sstream>
#include <stdexcept>

#include "plugins/mujoco/mujoco_handles.h"

namespace gymsim {
namespace {

namespace fs = std::filesystem;
using tinyxml2::XMLDocument;
using tinyxml2::XMLElement;

// MuJoCo's translation: mj_saveLastXML writes the last model mj_loadXML read, a process-wide
// state, so the two calls hold one lock against another URDF's (an MJCF loaded on another
// thread in between, mujoco_handles.cc's compile, does not take it)
std::string mujoco_translation(const std::string& path) {
  static std::mutex loader;
  static std::atomic<int> counter{0};
  const std::lock_guard<std::mutex> lock(loader);
  std::array<char, 1024> error{};
  const ModelPtr m(mj_loadXML(path.c_str(), nullptr, error.data(), static_cast<int>(error.size())));
  if (!m) throw std::runtime_error("cannot load " + path + ": " + one_line(error.data()));
  const fs::path out = fs::temp_directory_path() / ("gymsim-urdf-" + std::to_string(getpid()) +
                                                    "-" + std::to_string(counter++) + ".xml");
  struct Remove {
    fs::path p;
    ~Remove() {
      std::error_code ignored;
      fs::remove(p, ignored);
    }
  } remove{out};
  if (!mj_saveLastXML(out.c_str(), m.get(), error.data(), static_cast<int>(error.size())))
    throw std::runtime_error("cannot translate " + path + ": " + one_line(error.data()));
  std::ifstream in(out);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// the <joint> elements in document order (MuJoCo's joint order: depth first)
void joints_of(XMLElement* e, std::vector<XMLElement*>& out) {
  for (XMLElement* c = e->FirstChildElement(); c; c = c->NextSiblingElement()) {
    if (std::string(c->Name()) == "joint") out.push_back(c);
    joints_of(c, out);
  }
}

}  // namespace

bool is_urdf(const std::string& path) {
  XMLDocument doc;
  if (doc.LoadFile(path.c_str()) != tinyxml2::XML_SUCCESS) return false;
  const XMLElement* root = doc.RootElement();
  return root && std::string(root->Name()) == "robot";
}

UrdfMjcf urdf_to_mjcf(const std::string& path) {
  const std::string translated = mujoco_translation(path);
  XMLDocument doc;
  if (doc.Parse(translated.c_str(), translated.size()) != tinyxml2::XML_SUCCESS)
    throw std::runtime_error("cannot load " + path + ": MuJoCo's translation does not parse");
  XMLElement* root = doc.RootElement();
  UrdfMjcf out;
  // meshes relative to the URDF, as MuJoCo found them
  XMLElement* compiler = root->FirstChildElement("compiler");
  if (!compiler) compiler = root->InsertNewChildElement("compiler");
  const XMLElement* asset = root->FirstChildElement("asset");
  if (asset && asset->FirstChildElement("mesh") && !compiler->Attribute("meshdir")) {
    compiler->SetAttribute("meshdir",
                           fs::absolute(path).parent_path().lexically_normal().string().c_str());
  }
  // a URDF has no picture settings: the shipped models' off-screen buffer (MuJoCo's 640x480
  // default is smaller than a picture's default size)
  if (!root->FirstChildElement("visual")) {
    XMLElement* global = root->InsertNewChildElement("visual")->InsertNewChildElement("global");
    global->SetAttribute("offwidth", 1920);
    global->SetAttribute("offheight", 1080);
  }
  XMLElement* actuator = root->FirstChildElement("actuator");
  if (!actuator || !actuator->FirstChildElement()) {
    std::vector<XMLElement*> joints;
    if (XMLElement* world = root->FirstChildElement("worldbody")) joints_of(world, joints);
    if (!actuator) actuator = root->InsertNewChildElement("actuator");
    for (size_t j = 1; j < joints.size(); ++j) {
      const char* name = joints[j]->Attribute("name");
      if (!name) continue;  // MuJoCo names every joint it translates from URDF
      XMLElement* motor = actuator->InsertNewChildElement("motor");
      motor->SetAttribute("name", (std::string("u_") + name).c_str());
      motor->SetAttribute("joint", name);
      motor->SetAttribute("gear", "1");
      out.motors_added.push_back(name);
    }
  }
  tinyxml2::XMLPrinter printer;
  doc.Print(&printer);
  out.xml = printer.CStr();
  if (out.xml.empty() || out.xml.back() != '\n') out.xml += '\n';
  return out;
}

}  // namespace gymsim
