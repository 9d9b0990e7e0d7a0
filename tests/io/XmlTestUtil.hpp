#pragma once
// A small DOM built with expat (a real XML parser), so tests can check that SVG output is
// well-formed and inspect its structure. Shared by the io and cli tests.

#include <expat.h>

#include <map>
#include <memory>
#include <string>
#include <vector>

namespace dockpilot::test {

struct XmlNode {
  std::string name;
  std::map<std::string, std::string> attrs;
  std::string text;  // concatenated character data (entities decoded)
  std::vector<std::unique_ptr<XmlNode>> children;

  /// All descendants (depth first, including this node) with the given element name.
  void find_all(const std::string& n, std::vector<const XmlNode*>& out) const {
    if (name == n) out.push_back(this);
    for (const auto& c : children) c->find_all(n, out);
  }
  std::vector<const XmlNode*> all(const std::string& n) const {
    std::vector<const XmlNode*> out;
    find_all(n, out);
    return out;
  }
};

struct XmlParseResult {
  bool ok = false;
  std::string error;
  std::unique_ptr<XmlNode> root;
};

inline XmlParseResult parse_xml(const std::string& doc) {
  struct Ctx {
    std::unique_ptr<XmlNode> root;
    std::vector<XmlNode*> stack;
  } ctx;
  XML_Parser p = XML_ParserCreate("UTF-8");
  XML_SetUserData(p, &ctx);
  XML_SetElementHandler(
      p,
      [](void* ud, const XML_Char* name, const XML_Char** atts) {
        auto* c = static_cast<Ctx*>(ud);
        auto node = std::make_unique<XmlNode>();
        node->name = name;
        for (int i = 0; atts[i] != nullptr; i += 2) node->attrs[atts[i]] = atts[i + 1];
        XmlNode* raw = node.get();
        if (c->stack.empty()) {
          c->root = std::move(node);
        } else {
          c->stack.back()->children.push_back(std::move(node));
        }
        c->stack.push_back(raw);
      },
      [](void* ud, const XML_Char*) { static_cast<Ctx*>(ud)->stack.pop_back(); });
  XML_SetCharacterDataHandler(p, [](void* ud, const XML_Char* s, int len) {
    auto* c = static_cast<Ctx*>(ud);
    if (!c->stack.empty()) c->stack.back()->text.append(s, static_cast<std::size_t>(len));
  });
  XmlParseResult r;
  if (XML_Parse(p, doc.data(), static_cast<int>(doc.size()), 1) == XML_STATUS_ERROR) {
    r.error = std::string(XML_ErrorString(XML_GetErrorCode(p))) + " at line " +
              std::to_string(XML_GetCurrentLineNumber(p));
  } else {
    r.ok = true;
    r.root = std::move(ctx.root);
  }
  XML_ParserFree(p);
  return r;
}

}  // namespace dockpilot::test
