#include "racsim/io/urdf_reader.h"

#include "racsim/io/input_file.h"

#include <tinyxml.h>
#include <urdf_model/model.h>

#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <cstdlib>
#include <fstream>
#include <locale>
#include <map>
#include <memory>
#include <set>
#include <sstream>

#include "racsim/core/error.h"
#include "racsim/core/strings.h"
#include "racsim/model/serial_description.h"

namespace racsim::io {

using Eigen::Matrix3d;
using Eigen::Vector3d;

namespace {

// Where each <link> and <joint> starts, by name (for the messages).
struct Lines {
  std::map<std::string, std::string> link, joint;  // ":line:column"
};

// "<path>:<line>:<column>: ", where an element starts.
std::string at_element(const std::string& path, const TiXmlElement* el) {
  return path + ":" + std::to_string(el->Row()) + ":" + std::to_string(el->Column()) + ": ";
}

// "<path>:<line>:<column>: link 'name': " (the line and column when the element is known).
std::string located(const std::string& path, const std::map<std::string, std::string>& where, const char* what,
                    const std::string& name) {
  const auto it = where.find(name);
  return path + (it != where.end() ? it->second : std::string()) + ": " + what + " '" + name + "': ";
}

Lines element_lines(const TiXmlDocument& doc) {
  Lines l;
  const TiXmlElement* robot = doc.FirstChildElement("robot");
  for (const TiXmlElement* e = robot ? robot->FirstChildElement() : nullptr; e; e = e->NextSiblingElement()) {
    const char* name = e->Attribute("name");
    if (!name) continue;
    const std::string at = ":" + std::to_string(e->Row()) + ":" + std::to_string(e->Column());
    if (e->ValueStr() == "link") l.link[name] = at;
    if (e->ValueStr() == "joint") l.joint[name] = at;
  }
  return l;
}

// The text before TinyXML sees it (TinyXML parses nesting recursively and keeps no trace of
// what follows the root element): control characters, nesting depth, element and link counts,
// one <robot> element and nothing but comments and whitespace around it. Linear in the text.
void check_xml_shape(const std::string& xml, const std::string& path) {
  int line = 1, col = 1;
  std::size_t i = 0;
  auto where = [&]() { return path + ":" + std::to_string(line) + ":" + std::to_string(col) + ": "; };
  auto advance = [&](std::size_t to) {
    for (; i < to && i < xml.size(); ++i) {
      if (xml[i] == '\n') ++line, col = 1;
      else ++col;
    }
  };
  auto skip_past = [&](const char* end, const char* what) {
    const std::size_t at = xml.find(end, i);
    if (at == std::string::npos) throw InputError(where() + "not valid XML: " + what + " never ends");
    advance(at + std::strlen(end));
  };
  for (std::size_t k = 0; k < xml.size(); ++k) {  // XML 1.0 has no other control characters
    const auto c = static_cast<unsigned char>(xml[k]);
    if ((c < 0x20 && c != '\t' && c != '\n' && c != '\r') || c == 0x7f) {
      advance(k);
      char hex[8];
      std::snprintf(hex, sizeof hex, "0x%02x", c);
      throw InputError(where() + "a control character (" + hex + ") in the file: not XML text");
    }
  }
  int depth = 0;
  std::size_t elements = 0, links = 0;
  bool root_seen = false, root_closed = false;
  while (i < xml.size()) {
    const char c = xml[i];
    if (c != '<') {
      if (depth == 0 && !std::isspace(static_cast<unsigned char>(c)))
        throw InputError(where() + (root_closed ? "text after </robot>: a URDF file is one <robot> element"
                                                : "text before <robot>: a URDF file is one <robot> element"));
      advance(i + 1);
      continue;
    }
    if (xml.compare(i, 4, "<!--") == 0) {
      skip_past("-->", "a comment");
      continue;
    }
    if (xml.compare(i, 9, "<![CDATA[") == 0) {
      skip_past("]]>", "a CDATA section");
      continue;
    }
    if (xml.compare(i, 2, "<?") == 0) {
      skip_past("?>", "a processing instruction");
      continue;
    }
    if (xml.compare(i, 2, "<!") == 0) {
      if (root_seen) throw InputError(where() + "a <!...> declaration inside or after <robot>");
      skip_past(">", "a declaration");
      continue;
    }
    const bool closing = xml.compare(i, 2, "</") == 0;
    const int tag_line = line, tag_col = col;
    const std::size_t name_at = i + (closing ? 2 : 1);
    std::size_t name_end = name_at;
    while (name_end < xml.size() && !std::isspace(static_cast<unsigned char>(xml[name_end])) && xml[name_end] != '>' &&
           xml[name_end] != '/')
      ++name_end;
    const std::string name = xml.substr(name_at, std::min<std::size_t>(name_end - name_at, 64));
    // To the tag's end, past quoted attribute values.
    std::size_t k = name_end;
    char quote = 0;
    for (; k < xml.size(); ++k) {
      if (quote) {
        if (xml[k] == quote) quote = 0;
      } else if (xml[k] == '"' || xml[k] == '\'') {
        quote = xml[k];
      } else if (xml[k] == '>') {
        break;
      }
    }
    if (k >= xml.size()) throw InputError(where() + "not valid XML: the tag <" + name + " never ends");
    const bool empty = !closing && k > name_end && xml[k - 1] == '/';
    auto at_tag = [&]() { return path + ":" + std::to_string(tag_line) + ":" + std::to_string(tag_col) + ": "; };
    if (closing) {
      if (--depth == 0) root_closed = true;
    } else {
      if (depth == 0) {
        if (root_seen)
          throw InputError(at_tag() + "a second top-level element <" + name + ">: a URDF file is one <robot> element");
        if (name != "robot") throw InputError(at_tag() + "not a URDF file: the top element is <" + name + ">, not <robot>");
        root_seen = true;
      }
      if (++elements > kMaxUrdfElements)
        throw InputError(at_tag() + "more than " + std::to_string(kMaxUrdfElements) + " XML elements (the limit)");
      if (depth == 1 && name == "link" && ++links > kMaxUrdfLinks)
        throw InputError(at_tag() + "more than " + std::to_string(kMaxUrdfLinks) + " links (the limit)");
      if (!empty && ++depth > kMaxUrdfDepth)
        throw InputError(at_tag() + "XML nested more than " + std::to_string(kMaxUrdfDepth) + " levels deep (the limit)");
      if (empty && depth == 0) root_closed = true;
    }
    advance(k + 1);
  }
}

// The numbers the model is read from, checked first with their lines (a value such as "0,05"
// or "nan" is an error, never a 0 that would make a link silently massless).

// A decimal number as XML Schema's xs:double writes it, without its special values: an optional
// sign, digits with an optional point, an optional exponent (not 0x10, which strtod takes for 16).
bool decimal(const std::string& w) {
  std::size_t k = 0;
  auto digits = [&]() {
    std::size_t n = 0;
    while (k < w.size() && std::isdigit(static_cast<unsigned char>(w[k]))) ++k, ++n;
    return n;
  };
  if (k < w.size() && (w[k] == '+' || w[k] == '-')) ++k;
  std::size_t n = digits();
  if (k < w.size() && w[k] == '.') ++k, n += digits();
  if (n == 0) return false;
  if (k < w.size() && (w[k] == 'e' || w[k] == 'E')) {
    ++k;
    if (k < w.size() && (w[k] == '+' || w[k] == '-')) ++k;
    if (digits() == 0) return false;
  }
  return k == w.size();
}

// The numbers of an attribute (none when it is absent), each decimal and finite; an InputError
// at the element otherwise.
std::vector<double> numbers_of(const TiXmlElement* owner, const char* what, const TiXmlElement* el, const char* attr,
                               int count, const char* unit, const std::string& path) {
  const char* text = el ? el->Attribute(attr) : nullptr;
  if (!text) return {};
  std::istringstream ss(text);
  ss.imbue(std::locale::classic());
  std::vector<double> v;
  bool ok = true;
  for (std::string word; ss >> word;) {
    double x = NAN;
    if (decimal(word)) {
      std::istringstream ws(word);
      ws.imbue(std::locale::classic());
      if (!(ws >> x)) x = NAN;  // beyond double's range
    }
    ok = ok && std::isfinite(x);
    v.push_back(x);
  }
  if (ok && static_cast<int>(v.size()) == count) return v;
  const char* name = owner->Attribute("name");
  throw InputError(at_element(path, el) + what + " '" + (name ? name : "?") + "': <" + el->ValueStr() + " " + attr +
                   "=\"" + text + "\">: expected " +
                   (count == 1 ? std::string("a finite decimal number") : std::to_string(count) + " finite decimal numbers") +
                   " (" + unit + ")");
}

// The numbers the model is read from, checked first with their lines and columns (a value such
// as "0,05", "nan" or "0x10" is an error, never a value that would make a link silently
// massless), and the joints' <limit>, <dynamics> and <axis> as the DH table's drives are
// checked: limits ordered, effort, velocity, damping and friction not negative, an axis with a
// direction.
void check_numbers(const TiXmlElement* robot, const std::string& path) {
  auto check = [&](const TiXmlElement* owner, const char* what, const TiXmlElement* el, const char* attr, int count,
                   const char* unit) { return numbers_of(owner, what, el, attr, count, unit, path); };
  for (const TiXmlElement* e = robot->FirstChildElement("link"); e; e = e->NextSiblingElement("link")) {
    const TiXmlElement* in = e->FirstChildElement("inertial");
    if (!in) continue;
    check(e, "link", in->FirstChildElement("mass"), "value", 1, "kg");
    const TiXmlElement* I = in->FirstChildElement("inertia");
    for (const char* c : {"ixx", "ixy", "ixz", "iyy", "iyz", "izz"}) check(e, "link", I, c, 1, "kg*m^2");
    check(e, "link", in->FirstChildElement("origin"), "xyz", 3, "m");
    check(e, "link", in->FirstChildElement("origin"), "rpy", 3, "rad");
  }
  for (const TiXmlElement* e = robot->FirstChildElement("joint"); e; e = e->NextSiblingElement("joint")) {
    const char* jn = e->Attribute("name");
    const std::string joint = std::string("joint '") + (jn ? jn : "?") + "': ";
    check(e, "joint", e->FirstChildElement("origin"), "xyz", 3, "m");
    check(e, "joint", e->FirstChildElement("origin"), "rpy", 3, "rad");
    const TiXmlElement* axis = e->FirstChildElement("axis");
    const std::vector<double> a = check(e, "joint", axis, "xyz", 3, "1");
    if (!a.empty() && a[0] == 0 && a[1] == 0 && a[2] == 0)
      throw InputError(at_element(path, axis) + joint + "<axis xyz=\"" + axis->Attribute("xyz") +
                       "\">: expected a direction, found the zero vector");
    // A value that must not be negative, as the DH table's drives (B, Tc) and limits.
    const auto not_negative = [&](const TiXmlElement* el, const char* attr, const char* unit) {
      const std::vector<double> v = check(e, "joint", el, attr, 1, unit);
      if (!v.empty() && v[0] < 0)
        throw InputError(at_element(path, el) + joint + "<" + el->ValueStr() + " " + attr + "=\"" + el->Attribute(attr) +
                         "\">: expected a number >= 0 (" + unit + "), found " + format_number(v[0]));
    };
    const TiXmlElement* dyn = e->FirstChildElement("dynamics");
    not_negative(dyn, "damping", "N*m*s/rad or N*s/m");
    not_negative(dyn, "friction", "N*m or N");
    const TiXmlElement* lim = e->FirstChildElement("limit");
    const auto lower = check(e, "joint", lim, "lower", 1, "rad or m"), upper = check(e, "joint", lim, "upper", 1, "rad or m");
    if (!lower.empty() && !upper.empty() && lower[0] > upper[0])
      throw InputError(at_element(path, lim) + joint + "<limit lower=\"" + lim->Attribute("lower") + "\" upper=\"" +
                       lim->Attribute("upper") + "\">: expected lower <= upper");
    not_negative(lim, "velocity", "rad/s or m/s");
    not_negative(lim, "effort", "N*m or N");
  }
}

struct Rigid {  // a pose: R the frame's axes, p its origin, both in the parent's coordinates
  Matrix3d R = Matrix3d::Identity();
  Vector3d p = Vector3d::Zero();
  Rigid operator*(const Rigid& b) const { return {R * b.R, p + R * b.p}; }
};

Rigid pose_of(const urdf::Pose& P) {
  double x, y, z, w;
  P.rotation.getQuaternion(x, y, z, w);
  return {Eigen::Quaterniond(w, x, y, z).normalized().toRotationMatrix(),
          Vector3d(P.position.x, P.position.y, P.position.z)};
}

// A rotation Q with Q z = a (unit): the joint frame turned so that its axis is z.
Matrix3d align_z(Vector3d a) {
  a /= a.cwiseAbs().maxCoeff();  // first to the order of 1: 1e200 or 1e-200 components keep their direction
  a.normalize();
  return Eigen::Quaterniond::FromTwoVectors(Vector3d::UnitZ(), a).toRotationMatrix();
}

// A body's mass, first moment and inertia about a frame's origin.
struct Body {
  double m = 0;
  Vector3d h = Vector3d::Zero();
  Matrix3d I = Matrix3d::Zero();
};

Body body_of(const urdf::Inertial& in) {
  const Rigid c = pose_of(in.origin);
  const Matrix3d Ic = c.R * model::inertia_tensor(in.ixx, in.iyy, in.izz, in.ixy, in.iyz, in.ixz) * c.R.transpose();
  Body b;
  b.m = in.mass;
  b.h = in.mass * c.p;
  b.I = Ic + in.mass * (c.p.squaredNorm() * Matrix3d::Identity() - c.p * c.p.transpose());
  return b;
}

// b, given in a frame at pose T of the target frame, in the target frame.
Body moved(const Body& b, const Rigid& T) {
  const Vector3d Rh = T.R * b.h;
  const Matrix3d outer = Rh * T.p.transpose();
  Body o;
  o.m = b.m;
  o.h = Rh + b.m * T.p;
  o.I = T.R * b.I * T.R.transpose() - b.m * (T.p * T.p.transpose()) - outer - outer.transpose();
  o.I.diagonal().array() += b.m * T.p.squaredNorm() + 2 * T.p.dot(Rh);
  return o;
}

bool movable(const urdf::Joint& j) {
  return j.type == urdf::Joint::REVOLUTE || j.type == urdf::Joint::CONTINUOUS || j.type == urdf::Joint::PRISMATIC;
}

const char* type_name(int t) {
  switch (t) {
    case urdf::Joint::REVOLUTE: return "revolute";
    case urdf::Joint::CONTINUOUS: return "continuous";
    case urdf::Joint::PRISMATIC: return "prismatic";
    case urdf::Joint::FLOATING: return "floating";
    case urdf::Joint::PLANAR: return "planar";
    case urdf::Joint::FIXED: return "fixed";
    default: return "unknown";
  }
}

// The bodies of a fixed subtree (a tool, a flange and what hangs from it) into `lumped`: `T` is
// the pose of `leaf`'s frame in the frame `lumped` is written in. Iterative: a chain of many
// fixed links does not grow the stack.
void lump_fixed(const urdf::Link& leaf, const Rigid& T, Body& lumped) {
  std::vector<std::pair<const urdf::Link*, Rigid>> todo{{&leaf, T}};
  while (!todo.empty()) {
    const auto [link, pose] = todo.back();
    todo.pop_back();
    if (link->inertial) {
      const Body b = moved(body_of(*link->inertial), pose);
      lumped.m += b.m, lumped.h += b.h, lumped.I += b.I;
    }
    for (std::size_t k = 0; k < link->child_joints.size(); ++k)
      todo.emplace_back(link->child_links[k].get(), pose * pose_of(link->child_joints[k]->parent_to_joint_origin_transform));
  }
}

// The links whose subtree has a movable joint: one pass over the tree from the root (children
// after their parents, then in reverse), so that the chain walk asks in constant time.
std::set<const urdf::Link*> moving_subtrees(const urdf::Link& root) {
  std::vector<const urdf::Link*> order{&root};
  for (std::size_t k = 0; k < order.size(); ++k)
    for (const auto& c : order[k]->child_links) order.push_back(c.get());
  std::set<const urdf::Link*> moving;
  for (std::size_t k = order.size(); k-- > 0;) {
    const urdf::Link& l = *order[k];
    for (std::size_t c = 0; c < l.child_joints.size(); ++c)
      if (movable(*l.child_joints[c]) || moving.count(l.child_links[c].get())) {
        moving.insert(&l);
        break;
      }
  }
  return moving;
}

// The URDF's kinematic tree in urdfdom_headers' types (header-only: urdf_model/), read from the
// TinyXML document after check_numbers(). It reads what a serial arm's dynamics need: every
// link's <inertial>, every joint's type, origin, parent, child, axis, <limit> and <dynamics>
// (visuals, collisions, materials, mimic and safety are not read). The numbers are converted by
// the headers' own urdf::strToDouble and the origins by urdf::Pose's own parsing (roll, pitch,
// yaw to a quaternion), as urdfdom's parser converts them. The tree is built as urdfdom builds
// it: children in the order of the joints' names, one root.
std::shared_ptr<urdf::ModelInterface> read_model(const TiXmlElement* robot, const std::string& path, const Lines& lines) {
  auto at_link = [&](const std::string& name) { return located(path, lines.link, "link", name); };
  auto at_joint = [&](const std::string& name) { return located(path, lines.joint, "joint", name); };
  auto number = [](const TiXmlElement* el, const char* attr, double fallback) {
    const char* text = el ? el->Attribute(attr) : nullptr;
    return text ? urdf::strToDouble(text) : fallback;
  };
  auto pose = [](const TiXmlElement* el) {
    urdf::Pose p;  // identity
    if (!el) return p;
    if (const char* xyz = el->Attribute("xyz")) p.position.init(xyz);
    if (const char* rpy = el->Attribute("rpy")) p.rotation.init(rpy);
    return p;
  };
  auto model = std::make_shared<urdf::ModelInterface>();
  if (const char* name = robot->Attribute("name")) model->name_ = name;
  for (const TiXmlElement* e = robot->FirstChildElement("link"); e; e = e->NextSiblingElement("link")) {
    auto link = std::make_shared<urdf::Link>();
    if (!e->Attribute("name")) throw InputError(at_element(path, e) + "a <link> without a name");
    link->name = e->Attribute("name");
    if (const TiXmlElement* in = e->FirstChildElement("inertial")) {
      auto inertial = std::make_shared<urdf::Inertial>();
      inertial->origin = pose(in->FirstChildElement("origin"));
      const TiXmlElement* mass = in->FirstChildElement("mass");
      if (!mass || !mass->Attribute("value")) throw InputError(at_link(link->name) + "<inertial> without <mass value>");
      inertial->mass = number(mass, "value", 0);
      const TiXmlElement* I = in->FirstChildElement("inertia");
      for (const char* c : {"ixx", "ixy", "ixz", "iyy", "iyz", "izz"})
        if (!I || !I->Attribute(c))
          throw InputError(at_link(link->name) + "<inertial> without <inertia " + c + "> (give all six of ixx ixy ixz iyy iyz izz)");
      inertial->ixx = number(I, "ixx", 0), inertial->ixy = number(I, "ixy", 0), inertial->ixz = number(I, "ixz", 0);
      inertial->iyy = number(I, "iyy", 0), inertial->iyz = number(I, "iyz", 0), inertial->izz = number(I, "izz", 0);
      link->inertial = inertial;
    }
    if (!model->links_.emplace(link->name, link).second) throw InputError(at_link(link->name) + "a second link of this name");
  }
  if (model->links_.empty()) throw InputError(path + ": the URDF has no link");
  const std::map<std::string, decltype(urdf::Joint::type)> types = {
      {"revolute", urdf::Joint::REVOLUTE}, {"continuous", urdf::Joint::CONTINUOUS},
      {"prismatic", urdf::Joint::PRISMATIC}, {"fixed", urdf::Joint::FIXED},
      {"floating", urdf::Joint::FLOATING}, {"planar", urdf::Joint::PLANAR}};
  for (const TiXmlElement* e = robot->FirstChildElement("joint"); e; e = e->NextSiblingElement("joint")) {
    auto j = std::make_shared<urdf::Joint>();
    if (!e->Attribute("name")) throw InputError(at_element(path, e) + "a <joint> without a name");
    j->name = e->Attribute("name");
    j->type = types.at(e->Attribute("type"));  // known: checked before
    j->parent_to_joint_origin_transform = pose(e->FirstChildElement("origin"));
    for (auto [tag, out] : {std::pair{"parent", &j->parent_link_name}, std::pair{"child", &j->child_link_name}}) {
      const TiXmlElement* el = e->FirstChildElement(tag);
      if (!el || !el->Attribute("link")) throw InputError(at_joint(j->name) + "no <" + tag + " link=\"...\">");
      *out = el->Attribute("link");
      if (!model->links_.count(*out)) throw InputError(at_joint(j->name) + "its " + tag + " link '" + *out + "' is not in the file");
    }
    j->axis = urdf::Vector3(1, 0, 0);  // the URDF's default
    if (const TiXmlElement* axis = e->FirstChildElement("axis"))
      if (axis->Attribute("xyz")) j->axis.init(axis->Attribute("xyz"));
    if (const TiXmlElement* lim = e->FirstChildElement("limit")) {
      auto l = std::make_shared<urdf::JointLimits>();
      l->lower = number(lim, "lower", 0), l->upper = number(lim, "upper", 0);
      l->effort = number(lim, "effort", 0), l->velocity = number(lim, "velocity", 0);
      j->limits = l;
    } else if (j->type == urdf::Joint::REVOLUTE || j->type == urdf::Joint::PRISMATIC) {
      throw InputError(at_joint(j->name) + "a " + e->Attribute("type") + " joint needs <limit> (lower, upper, effort, velocity)");
    }
    if (const TiXmlElement* dyn = e->FirstChildElement("dynamics")) {
      auto d = std::make_shared<urdf::JointDynamics>();
      d->damping = number(dyn, "damping", 0), d->friction = number(dyn, "friction", 0);
      j->dynamics = d;
    }
    if (!model->joints_.emplace(j->name, j).second) throw InputError(at_joint(j->name) + "a second joint of this name");
  }
  // Each link's parent; a cycle of links (each the child of one joint, none reaching a root) is
  // refused before the tree is linked: its shared pointers would hold each other forever.
  std::map<std::string, std::string> up;
  for (const auto& [name, j] : model->joints_) up[j->child_link_name] = j->parent_link_name;
  std::map<std::string, int> state;  // 1: on the current walk up, 2: reaches a root
  for (const auto& entry : model->links_) {
    std::vector<std::string> walk;
    for (std::string cur = entry.first;;) {
      int& st = state[cur];
      if (st == 2) break;
      if (st == 1) throw InputError(at_link(cur) + "not a chain: its joints form a loop (the link is its own ancestor)");
      st = 1;
      walk.push_back(cur);
      const auto it = up.find(cur);
      if (it == up.end()) break;  // a root
      cur = it->second;
    }
    for (const auto& w : walk) state[w] = 2;
  }
  // The tree (urdfdom's initTree, initRoot): joints in name order; the one link without a parent is the root.
  std::map<std::string, std::string> parent_of;
  for (const auto& [name, j] : model->joints_) {
    const urdf::LinkSharedPtr parent = model->links_.at(j->parent_link_name);
    const urdf::LinkSharedPtr child = model->links_.at(j->child_link_name);
    child->setParent(parent);
    child->parent_joint = j;
    parent->child_joints.push_back(j);
    parent->child_links.push_back(child);
    parent_of[j->child_link_name] = j->parent_link_name;
  }
  for (const auto& [name, link] : model->links_) {
    if (parent_of.count(name)) continue;
    if (model->root_link_)
      throw InputError(path + ": two root links, '" + model->root_link_->name + "' and '" + name +
                       "' (a serial arm hangs from one link)");
    model->root_link_ = link;
  }
  if (!model->root_link_) throw InputError(path + ": the URDF has no root link (its joints form a loop)");
  return model;
}

}  // namespace

model::SerialDescription read_urdf(const std::string& path, std::vector<std::string>* warnings) {
  const std::string xml = read_text_file(path, kMaxUrdfBytes, "URDF file");
  check_xml_shape(xml, path);
  TiXmlDocument doc;
  doc.Parse(xml.c_str());
  if (doc.Error())
    throw InputError(path + ":" + std::to_string(doc.ErrorRow()) + ":" + std::to_string(doc.ErrorCol()) +
                     ": not valid XML: " + doc.ErrorDesc());
  if (!doc.FirstChildElement("robot")) throw InputError(path + ": not a URDF file (no <robot> element)");
  const Lines lines = element_lines(doc);
  auto at_link = [&](const std::string& name) { return located(path, lines.link, "link", name); };
  auto at_joint = [&](const std::string& name) { return located(path, lines.joint, "joint", name); };
  // Every <joint> element's type first.
  const TiXmlElement* robot = doc.FirstChildElement("robot");
  for (const TiXmlElement* e = robot->FirstChildElement("joint"); e; e = e->NextSiblingElement("joint")) {
    const char* name = e->Attribute("name");
    const std::string type = e->Attribute("type") ? e->Attribute("type") : "";
    const std::vector<std::string> known = {"revolute", "continuous", "prismatic", "fixed", "floating", "planar"};
    if (std::find(known.begin(), known.end(), type) == known.end()) {
      std::string msg = at_element(path, e) + "joint '" + (name ? name : "?") +
                        "': unknown joint type \"" + type + "\" (a serial arm takes revolute, continuous, prismatic, fixed)";
      const std::string close = closest_match(type, known);
      if (!close.empty()) msg += "; did you mean \"" + close + "\"?";
      throw InputError(msg);
    }
  }
  check_numbers(robot, path);
  // <transmission> is not read: its reduction is no gear ratio of racsim's (the drives, with the
  // rotor inertia and friction a ratio acts through, are the scenario's plant.drives). Said, not
  // silently dropped.
  auto reduction_of = [](const TiXmlElement* t) -> std::string {  // the old format's, else an actuator's
    for (const TiXmlElement* holder = t; holder; holder = holder == t ? t->FirstChildElement() : holder->NextSiblingElement())
      if (const TiXmlElement* r = holder->FirstChildElement("mechanicalReduction"); r && r->GetText()) return r->GetText();
    return "";
  };
  for (const TiXmlElement* t = robot->FirstChildElement("transmission"); t && warnings;
       t = t->NextSiblingElement("transmission")) {
    const std::string reduction = reduction_of(t);
    warnings->push_back(at_element(path, t) + "transmission '" + (t->Attribute("name") ? t->Attribute("name") : "?") +
                        "'" + (reduction.empty() ? "" : " (mechanicalReduction " + reduction + ")") +
                        " is not read: a gear ratio, rotor inertia and motor friction are the scenario's plant.drives "
                        "(docs/scenario.md)");
  }
  // A link that is the child of two joints closes a loop.
  std::map<std::string, std::vector<std::string>> parents;
  for (const TiXmlElement* e = robot->FirstChildElement("joint"); e; e = e->NextSiblingElement("joint")) {
    const TiXmlElement* child = e->FirstChildElement("child");
    if (child && child->Attribute("link") && e->Attribute("name"))
      parents[child->Attribute("link")].push_back(e->Attribute("name"));
  }
  for (const auto& [child, joints] : parents)
    if (joints.size() > 1)
      throw InputError(at_link(child) + "not a chain: it is the child of " + std::to_string(joints.size()) +
                       " joints (" + join(joints, ", ") + "), a loop");
  std::shared_ptr<const urdf::ModelInterface> model;
  try {
    model = read_model(robot, path, lines);
  } catch (const InputError&) {
    throw;
  } catch (const std::exception& e) {  // urdfdom_headers' conversions (a number check_numbers let through)
    throw InputError(path + ": not a valid URDF: " + e.what());
  }
  for (const auto& [name, j] : model->joints_)
    if (j->type == urdf::Joint::FLOATING || j->type == urdf::Joint::PLANAR)
      throw InputError(at_joint(name) + "type " + type_name(j->type) +
                       " is not a joint of a serial arm (revolute, continuous, prismatic, fixed)");
  // Walk the chain from the root: fixed joints fold into transforms and lumped bodies.
  model::SerialDescription d;
  d.source = path;
  const urdf::Link* link = model->getRoot().get();
  if (!link) throw InputError(path + ": the URDF has no root link");
  const std::set<const urdf::Link*> moving = moving_subtrees(*link);
  Rigid to_next;               // from the current body frame to where the next joint hangs
  model::SerialLink* current = nullptr;  // the movable link being built
  Body lumped;                 // its body in its frame, with the fixed links hanging from it
  Rigid to_current;            // from the current movable link's frame to `link`'s frame
  auto finish = [&]() {
    if (!current) return;
    current->m = lumped.m;
    current->c = lumped.m > 0 ? Vector3d(lumped.h / lumped.m) : Vector3d::Zero();
    current->Ic = lumped.I - lumped.m * (current->c.squaredNorm() * Matrix3d::Identity() - current->c * current->c.transpose());
    // The parallel-axis terms of inputs finite one by one can overflow (m = 1e300 at 1e10 m).
    if (!std::isfinite(lumped.m) || !lumped.h.allFinite() || !lumped.I.allFinite() || !current->c.allFinite() ||
        !current->Ic.allFinite())
      throw InputError(at_link(current->name) + "its mass, centre of mass and inertia (with the fixed links lumped "
                       "into it) are not finite in double precision: inputs too large for the dynamics");
  };
  for (;;) {
    // The joints that lead further: movable ones, or fixed ones with movable joints below.
    std::vector<std::size_t> onward;
    for (std::size_t k = 0; k < link->child_joints.size(); ++k) {
      const urdf::Joint& j = *link->child_joints[k];
      if (movable(j) || moving.count(link->child_links[k].get())) onward.push_back(k);
      else if (current)  // a fixed subtree (a tool, a sensor): lumped into the current body
        lump_fixed(*link->child_links[k], to_current * pose_of(j.parent_to_joint_origin_transform), lumped);
    }
    if (onward.empty()) break;
    if (onward.size() > 1) {
      std::string names;
      for (std::size_t k : onward) names += (names.empty() ? "" : ", ") + link->child_joints[k]->name;
      throw InputError(at_link(link->name) + "not a chain: the arm branches here (joints " + names +
                       "); racsim simulates serial arms");
    }
    const urdf::Joint& j = *link->child_joints[onward[0]];
    const urdf::Link& child = *link->child_links[onward[0]];
    const Rigid origin = pose_of(j.parent_to_joint_origin_transform);
    if (!movable(j)) {  // fixed: fold the transform, and the child's body into the current one
      const Rigid T = to_current * origin;
      if (current && child.inertial) {
        const Body b = moved(body_of(*child.inertial), T);
        lumped.m += b.m, lumped.h += b.h, lumped.I += b.I;
      }
      if (current) to_current = T;
      else to_next = to_next * origin;
      link = &child;
      continue;
    }
    finish();
    if (d.links.size() >= static_cast<std::size_t>(kMaxJoints))
      throw InputError(at_joint(j.name) + "more than " + std::to_string(kMaxJoints) + " movable joints");
    if (!child.inertial)
      throw InputError(at_link(child.name) + "missing <inertial> (mass, origin and inertia of the link that joint '" +
                       j.name + "' moves)");
    model::SerialLink l;
    l.joint = j.name;
    l.name = child.name;
    l.prismatic = j.type == urdf::Joint::PRISMATIC;
    const Vector3d axis(j.axis.x, j.axis.y, j.axis.z);
    if (!(axis.cwiseAbs().maxCoeff() > 0)) throw InputError(at_joint(j.name) + "a zero axis");
    const Matrix3d Q = align_z(axis);
    const Rigid A = (current ? to_current : to_next) * origin;
    // From the previous body frame: for the first joint, from the root (the world).
    l.RA = A.R * Q;
    l.pA = A.p;
    l.RP = Q.transpose();
    l.pP = Vector3d::Zero();
    if (j.dynamics) l.damping = j.dynamics->damping, l.friction = j.dynamics->friction;
    if (j.limits && j.type != urdf::Joint::CONTINUOUS) {
      l.lower = j.limits->lower, l.upper = j.limits->upper;
    }
    if (j.limits) l.velocity = j.limits->velocity, l.effort = j.limits->effort;
    d.links.push_back(l);
    current = &d.links.back();
    lumped = body_of(*child.inertial);
    // B = parent · origin · Q Rz(q) Q^T = the URDF link frame: its inertial data stay in its axes.
    to_current = Rigid{};
    to_next = Rigid{};
    link = &child;
  }
  finish();
  if (d.links.empty()) throw InputError(path + ": the URDF has no movable joint");
  for (const auto& l : d.links) {
    std::string error;
    check_link_physics(l, &error, warnings);
    if (!error.empty()) throw InputError(at_link(l.name) + error);
  }
  return d;
}

}  // namespace racsim::io
