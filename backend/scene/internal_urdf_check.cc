#include "scene/internal_urdf_check.h"

#include <tinyxml.h>

#include <cstdlib>
#include <set>
#include <sstream>
#include <stdexcept>

namespace tandem::scene::internal {
namespace {

/** Context for error messages: the file and the element being checked. */
struct Where {
  explicit Where(const std::string& w, std::string e = "", int l = 0)
      : what(w), element(std::move(e)), line(l) {}
  const std::string& what;
  std::string element;  // e.g. "joint 'j2'"
  int line = 0;

  [[noreturn]] void Fail(const std::string& problem) const {
    std::ostringstream os;
    os << what;
    if (line > 0) {
      os << ":" << line;
    }
    os << ": ";
    if (!element.empty()) {
      os << element << ": ";
    }
    os << problem;
    throw std::runtime_error(os.str());
  }
};

/** Number of whitespace-separated doubles in s, or -1 if one of them is not a number. */
int CountNumbers(const char* s) {
  std::istringstream is(s);
  std::string tok;
  int n = 0;
  while (is >> tok) {
    char* end = nullptr;
    std::strtod(tok.c_str(), &end);
    if (end == tok.c_str() || *end != '\0') {
      return -1;
    }
    ++n;
  }
  return n;
}

void CheckNumbers(const TiXmlElement* e, const char* attr, int count, bool required,
                  const Where& w) {
  const char* v = e->Attribute(attr);
  const std::string name = std::string("<") + e->Value() + "> attribute '" + attr + "'";
  if (v == nullptr) {
    if (required) {
      w.Fail(name + " is missing");
    }
    return;
  }
  const int n = CountNumbers(v);
  if (n != count) {
    w.Fail(name + " = \"" + v + "\": expected " + std::to_string(count) + " number" +
           (count == 1 ? "" : "s"));
  }
}

void CheckOrigin(const TiXmlElement* parent, const Where& w) {
  if (const TiXmlElement* o = parent->FirstChildElement("origin")) {
    CheckNumbers(o, "xyz", 3, false, w);
    CheckNumbers(o, "rpy", 3, false, w);
  }
}

void CheckGeometry(const TiXmlElement* shape_parent, const Where& w) {
  const TiXmlElement* g = shape_parent->FirstChildElement("geometry");
  if (g == nullptr) {
    w.Fail(std::string("<") + shape_parent->Value() + "> has no <geometry>");
  }
  const TiXmlElement* s = g->FirstChildElement();
  if (s == nullptr) {
    w.Fail("<geometry> is empty");
  }
  const std::string kind = s->Value();
  if (kind == "box") {
    CheckNumbers(s, "size", 3, true, w);
  } else if (kind == "cylinder") {
    CheckNumbers(s, "radius", 1, true, w);
    CheckNumbers(s, "length", 1, true, w);
  } else if (kind == "sphere") {
    CheckNumbers(s, "radius", 1, true, w);
  } else if (kind == "mesh") {
    if (s->Attribute("filename") == nullptr) {
      w.Fail("<mesh> attribute 'filename' is missing");
    }
    CheckNumbers(s, "scale", 3, false, w);
  } else {
    w.Fail("unknown geometry <" + kind + "> (expected box, cylinder, sphere or mesh)");
  }
}

void CheckMaterial(const TiXmlElement* m, const Where& w) {
  if (const TiXmlElement* c = m->FirstChildElement("color")) {
    CheckNumbers(c, "rgba", 4, true, w);
  }
}

void CheckLink(const TiXmlElement* link, const std::string& what, UrdfOutline& out,
               std::set<std::string>& seen) {
  Where w{what, "<link>", link->Row()};
  const char* name = link->Attribute("name");
  if (name == nullptr || *name == '\0') {
    w.Fail("attribute 'name' is missing");
  }
  w.element = std::string("link '") + name + "'";
  if (!seen.insert(name).second) {
    w.Fail("a link of this name is defined twice");
  }
  out.links.push_back(name);
  for (const char* tag : {"visual", "collision"}) {
    for (auto* v = link->FirstChildElement(tag); v; v = v->NextSiblingElement(tag)) {
      w.line = v->Row();
      CheckOrigin(v, w);
      CheckGeometry(v, w);
      if (const TiXmlElement* m = v->FirstChildElement("material")) {
        CheckMaterial(m, w);
      }
    }
  }
  if (const TiXmlElement* in = link->FirstChildElement("inertial")) {
    w.line = in->Row();
    CheckOrigin(in, w);
    const TiXmlElement* mass = in->FirstChildElement("mass");
    if (mass == nullptr) {
      w.Fail("<inertial> has no <mass>");
    }
    CheckNumbers(mass, "value", 1, true, w);
  }
}

const std::set<std::string> kJointTypes = {"revolute", "continuous", "prismatic",
                                           "fixed",    "floating",   "planar"};

/** Returns the link named by <tag link=...>, failing if the element or link is missing. */
std::string JointEnd(const TiXmlElement* joint, const char* tag, const std::set<std::string>& links,
                     const Where& w) {
  const TiXmlElement* e = joint->FirstChildElement(tag);
  if (e == nullptr) {
    w.Fail(std::string("<") + tag + "> is missing");
  }
  const char* l = e->Attribute("link");
  if (l == nullptr) {
    w.Fail(std::string("<") + tag + "> attribute 'link' is missing");
  }
  if (!links.count(l)) {
    w.Fail(std::string(tag) + " link '" + l + "' not found");
  }
  return l;
}

void CheckJoint(const TiXmlElement* j, const std::string& what, const std::set<std::string>& links,
                UrdfOutline& out, std::map<std::string, std::string>& parent_of) {
  Where w{what, "<joint>", j->Row()};
  const char* name = j->Attribute("name");
  if (name == nullptr || *name == '\0') {
    w.Fail("attribute 'name' is missing");
  }
  w.element = std::string("joint '") + name + "'";
  if (out.joint_types.count(name)) {
    w.Fail("a joint of this name is defined twice");
  }
  const char* type = j->Attribute("type");
  if (type == nullptr) {
    w.Fail("attribute 'type' is missing");
  }
  if (!kJointTypes.count(type)) {
    w.Fail(std::string("type '") + type +
           "' is unknown (expected revolute, continuous, prismatic, fixed, floating or planar)");
  }
  out.joints.push_back(name);
  out.joint_types[name] = type;
  CheckOrigin(j, w);
  if (const TiXmlElement* a = j->FirstChildElement("axis")) {
    CheckNumbers(a, "xyz", 3, true, w);
  }
  const TiXmlElement* lim = j->FirstChildElement("limit");
  const std::string t = type;
  if (lim == nullptr && (t == "revolute" || t == "prismatic")) {
    w.Fail("<limit> is missing");
  }
  if (lim != nullptr) {
    for (const char* a : {"lower", "upper", "effort", "velocity"}) {
      CheckNumbers(lim, a, 1, false, w);
    }
  }
  const std::string parent = JointEnd(j, "parent", links, w);
  const std::string child = JointEnd(j, "child", links, w);
  if (parent == child) {
    w.Fail("parent and child are the same link '" + parent + "'");
  }
  if (parent_of.count(child)) {
    w.Fail("child link '" + child + "' already has a parent joint (a URDF is a tree)");
  }
  parent_of[child] = parent;
}

void CheckMimics(const TiXmlElement* robot, const UrdfOutline& out, const std::string& what) {
  for (auto* j = robot->FirstChildElement("joint"); j; j = j->NextSiblingElement("joint")) {
    const TiXmlElement* m = j->FirstChildElement("mimic");
    if (m == nullptr) {
      continue;
    }
    Where w{what, std::string("joint '") + j->Attribute("name") + "'", m->Row()};
    const char* leader = m->Attribute("joint");
    if (leader == nullptr) {
      w.Fail("<mimic> attribute 'joint' is missing");
    }
    if (!out.joint_types.count(leader)) {
      w.Fail(std::string("mimic joint '") + leader + "' not found");
    }
    CheckNumbers(m, "multiplier", 1, false, w);
    CheckNumbers(m, "offset", 1, false, w);
  }
}

void CheckTree(const UrdfOutline& out, const std::map<std::string, std::string>& parent_of,
               const std::string& what) {
  std::vector<std::string> roots;
  for (const auto& l : out.links) {
    if (!parent_of.count(l)) {
      roots.push_back(l);
    }
  }
  if (roots.empty()) {
    Where{what}.Fail("no root link (the joints form a cycle)");
  }
  if (roots.size() > 1) {
    Where{what}.Fail("more than one root link ('" + roots[0] + "' and '" + roots[1] +
                     "'): every link but one needs a parent joint");
  }
  // One root and one parent per link still allows a detached cycle; walk up from each link.
  for (const auto& l : out.links) {
    std::string at = l;
    for (size_t steps = 0; parent_of.count(at); ++steps) {
      if (steps > out.links.size()) {
        Where(what, "link '" + l + "'").Fail("is part of a joint cycle");
      }
      at = parent_of.at(at);
    }
  }
}

}  // namespace

UrdfOutline CheckUrdf(const std::string& xml, const std::string& what) {
  TiXmlDocument doc;
  doc.Parse(xml.c_str());
  if (doc.Error()) {
    Where{what, "", doc.ErrorRow()}.Fail(std::string("XML error: ") + doc.ErrorDesc());
  }
  const TiXmlElement* robot = doc.RootElement();
  if (robot == nullptr || std::string(robot->Value()) != "robot") {
    Where{what}.Fail("the root element must be <robot>");
  }
  UrdfOutline out;
  const char* rname = robot->Attribute("name");
  if (rname == nullptr) {
    Where{what, "<robot>", robot->Row()}.Fail("attribute 'name' is missing");
  }
  out.robot_name = rname;
  std::set<std::string> links;
  for (auto* l = robot->FirstChildElement("link"); l; l = l->NextSiblingElement("link")) {
    CheckLink(l, what, out, links);
  }
  if (out.links.empty()) {
    Where{what}.Fail("the robot has no <link>");
  }
  for (auto* m = robot->FirstChildElement("material"); m; m = m->NextSiblingElement("material")) {
    CheckMaterial(m, Where{what, "<material>", m->Row()});
  }
  std::map<std::string, std::string> parent_of;
  for (auto* j = robot->FirstChildElement("joint"); j; j = j->NextSiblingElement("joint")) {
    CheckJoint(j, what, links, out, parent_of);
  }
  CheckMimics(robot, out, what);
  CheckTree(out, parent_of, what);
  return out;
}

}  // namespace tandem::scene::internal
