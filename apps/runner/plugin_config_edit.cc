#include "runner/plugin_config_edit.h"

#include <string>

#include <tinyxml2.h>

#include <filesystem>
#include <vector>

#include "runner/xml_reader.h"

namespace dualhex::runner {
namespace {
namespace fs = std::filesystem;
using tinyxml2::XMLElement;

// <extension><plugin plugin="dualhex.vehicle"><instance .../></plugin></extension>
XMLElement* vehicle_instance(tinyxml2::XMLDocument& doc) {
  XMLElement* root = doc.RootElement();
  if (!root) return nullptr;
  for (XMLElement* ext = root->FirstChildElement("extension"); ext; ext = ext->NextSiblingElement("extension"))
    for (XMLElement* p = ext->FirstChildElement("plugin"); p; p = p->NextSiblingElement("plugin")) {
      const char* name = p->Attribute("plugin");
      if (name && std::string(name) == "dualhex.vehicle")
        if (XMLElement* inst = p->FirstChildElement("instance")) return inst;
    }
  return nullptr;
}

// The file that declares the instance, among path and the files it includes (depth first, as
// MuJoCo reads them; include paths are relative to the top model's directory). vfs_name is the
// name MuJoCo opens it by.
bool find_declaring_file(const fs::path& top_dir, const std::string& vfs_name, int depth, tinyxml2::XMLDocument* doc,
                         std::string* found_name, std::string* error) {
  const fs::path path = fs::path(vfs_name).is_absolute() ? fs::path(vfs_name) : top_dir / vfs_name;
  if (doc->LoadFile(path.string().c_str()) != tinyxml2::XML_SUCCESS) {
    *error = path.string() + ": cannot read: " + xml::one_line(doc->ErrorStr() ? doc->ErrorStr() : "unknown error");
    return false;
  }
  if (vehicle_instance(*doc)) {
    *found_name = vfs_name;
    return true;
  }
  if (depth >= 10) return false;  // MuJoCo's own include depth is bounded too
  std::vector<std::string> includes;
  for (XMLElement* e = doc->RootElement(); e; e = e->NextSiblingElement()) {
    std::vector<XMLElement*> stack{e};
    while (!stack.empty()) {
      XMLElement* x = stack.back();
      stack.pop_back();
      if (std::string(x->Name()) == "include" && x->Attribute("file")) includes.push_back(x->Attribute("file"));
      for (XMLElement* c = x->FirstChildElement(); c; c = c->NextSiblingElement()) stack.push_back(c);
    }
  }
  for (const std::string& inc : includes)
    if (find_declaring_file(top_dir, inc, depth + 1, doc, found_name, error)) return true;
  return false;
}
}  // namespace

bool add_plugin_config_to_vfs(const std::string& model_path, const std::map<std::string, std::string>& config,
                              mjVFS* vfs, std::string* error) {
  const fs::path top(model_path);
  tinyxml2::XMLDocument doc;
  std::string name, read_error;
  if (!find_declaring_file(top.parent_path(), top.filename().string(), 0, &doc, &name, &read_error)) {
    *error = read_error.empty()
                 ? model_path + ": --config needs a dualhex.vehicle plugin instance; the model and its includes have none"
                 : read_error;
    return false;
  }
  XMLElement* inst = vehicle_instance(doc);
  // MuJoCo compiles value="" to the same bytes as an absent key, so the plugin cannot see it:
  // a value left empty by mistake would silently fly the default. Said here, where the file is read.
  for (XMLElement* c = inst->FirstChildElement("config"); c; c = c->NextSiblingElement("config")) {
    const char* key = c->Attribute("key");
    const char* value = c->Attribute("value");
    if (key && value && std::string(value).find_first_not_of(" \t\r\n") == std::string::npos && !config.count(key)) {
      *error = (top.parent_path() / name).string() + ":" + std::to_string(c->GetLineNum()) + ": config key '" + key +
               "' has an empty value; allowed: the value (plugin/README.md lists each key's range), or no "
               "<config> element for the default";
      return false;
    }
  }
  for (const auto& [key, value] : config) {
    XMLElement* entry = nullptr;
    for (XMLElement* c = inst->FirstChildElement("config"); c && !entry; c = c->NextSiblingElement("config"))
      if (c->Attribute("key") && key == c->Attribute("key")) entry = c;
    if (!entry) {
      entry = doc.NewElement("config");
      entry->SetAttribute("key", key.c_str());
      inst->InsertEndChild(entry);
    }
    entry->SetAttribute("value", value.c_str());
  }
  tinyxml2::XMLPrinter printer;
  doc.Print(&printer);
  // The top file is opened by its full path, an included one by its include name.
  const std::string vfs_name = name == top.filename().string() ? model_path : name;
  if (mj_addBufferVFS(vfs, vfs_name.c_str(), printer.CStr(), printer.CStrSize() - 1) != 0) {
    *error = model_path + ": cannot hand the edited " + name + " to MuJoCo's virtual file system";
    return false;
  }
  return true;
}

}  // namespace dualhex::runner
