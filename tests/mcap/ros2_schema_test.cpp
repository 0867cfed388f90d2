// Every ROS 2 message definition a recording carries (ros2_schemas.cpp, written by hand) against
// the type the IDL compiles to: idlc's complete XTypes type objects in the topic descriptor, the
// very layout the CDR payload follows. Field names, types (with bounds) and order must agree for
// the top type and every type it uses, so an IDL change without the matching definition change
// fails here instead of as a recording no reader can decode.
// Cyclone's type library headers need dds.h and the QoS types before them.
#include <dds/dds.h>
#include <dds/ddsi/ddsi_xqos.h>
// Then the type objects and their deserialisers.
#include <dds/ddsi/ddsi_typelib.h>
#include <dds/ddsi/ddsi_xt_impl.h>
#include <dds/ddsrt/heap.h>
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cstring>
#include <deque>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "zeus/interface/messages.hpp"
#include "zeus/interface/ros2_schemas.hpp"

namespace zeus::interface {
namespace {

struct Field {
  std::string type;  // ROS 2 spelling: "float64", "string<=64", "sensor_msgs/PointField[]"
  std::string name;
};
using Fields = std::vector<Field>;
using Definitions = std::map<std::string, Fields>;  // "pkg/Name" -> fields in order

// "zeus_msgs::msg::dds_::SensorStatus_" -> "zeus_msgs/SensorStatus" (the .msg spelling).
std::string msg_name_of_idl(std::string_view idl) {
  const auto first = idl.find("::");
  const auto last = idl.rfind("::");
  if (first == std::string_view::npos || idl.size() < last + 3 || idl.back() != '_')
    return "?" + std::string(idl);
  return std::string(idl.substr(0, first)) + "/" +
         std::string(idl.substr(last + 2, idl.size() - last - 3));
}

// The IDL side: the complete type objects of one descriptor's type map, read by Cyclone's own
// deserialiser, rendered as the .msg would spell each member.
class IdlTypes {
 public:
  explicit IdlTypes(const dds_topic_descriptor_t& descriptor) {
    if (!(descriptor.m_flagset & DDS_TOPIC_XTYPES_METADATA)) {
      problems_.push_back("the descriptor carries no XTypes type information");
      return;
    }
    ddsi_sertype_cdr_data_t info{descriptor.type_information.sz,
                                 const_cast<std::uint8_t*>(descriptor.type_information.data)};
    ddsi_sertype_cdr_data_t map{descriptor.type_mapping.sz,
                                const_cast<std::uint8_t*>(descriptor.type_mapping.data)};
    info_ = ddsi_typeinfo_deser(&info);
    map_ = ddsi_typemap_deser(&map);
    if (!info_ || !map_) {
      problems_.push_back("the descriptor's type information does not deserialise");
      return;
    }
    const auto* top = static_cast<const ddsi_typeid*>(ddsi_typeinfo_complete_typeid(info_));
    std::deque<const DDS_XTypes_TypeIdentifier*> todo{&top->x};
    top_ = struct_name(top->x);
    std::set<std::string> seen;
    while (!todo.empty()) {
      const DDS_XTypes_TypeIdentifier* id = todo.front();
      todo.pop_front();
      const DDS_XTypes_CompleteStructType* s = find_struct(*id);
      if (!s) continue;
      const std::string name = msg_name_of_idl(s->header.detail.type_name);
      if (!seen.insert(name).second) continue;
      Fields& fields = definitions_[name];
      for (std::uint32_t i = 0; i < s->member_seq._length; ++i) {
        const DDS_XTypes_CompleteStructMember& m = s->member_seq._buffer[i];
        fields.push_back({render(m.common.member_type_id, todo), m.detail.name});
      }
    }
  }
  ~IdlTypes() {
    if (info_) ddsi_typeinfo_fini(info_);
    if (map_) ddsi_typemap_fini(map_);
    ddsrt_free(info_);
    ddsrt_free(map_);
  }
  IdlTypes(const IdlTypes&) = delete;
  IdlTypes& operator=(const IdlTypes&) = delete;

  const std::string& top() const { return top_; }
  const Definitions& definitions() const { return definitions_; }
  const std::vector<std::string>& problems() const { return problems_; }

 private:
  const DDS_XTypes_CompleteStructType* find_struct(const DDS_XTypes_TypeIdentifier& id) {
    if (id._d != DDS_XTypes_EK_COMPLETE) return nullptr;
    const auto& pairs = static_cast<const ddsi_typemap*>(map_)->x.identifier_object_pair_complete;
    for (std::uint32_t i = 0; i < pairs._length; ++i) {
      const auto& pair = pairs._buffer[i];
      if (pair.type_identifier._d != DDS_XTypes_EK_COMPLETE ||
          std::memcmp(pair.type_identifier._u.equivalence_hash, id._u.equivalence_hash,
                      sizeof(DDS_XTypes_EquivalenceHash)) != 0)
        continue;
      const DDS_XTypes_CompleteTypeObject& object = pair.type_object._u.complete;
      if (object._d == DDS_XTypes_TK_STRUCTURE) return &object._u.struct_type;
      problems_.push_back(fmt::format("type kind {} is not a struct", object._d));
      return nullptr;
    }
    problems_.push_back("a complete type is missing from the type map");
    return nullptr;
  }
  std::string struct_name(const DDS_XTypes_TypeIdentifier& id) {
    const DDS_XTypes_CompleteStructType* s = find_struct(id);
    return s ? msg_name_of_idl(s->header.detail.type_name) : "?";
  }
  std::string render(const DDS_XTypes_TypeIdentifier& id,
                     std::deque<const DDS_XTypes_TypeIdentifier*>& todo) {
    switch (id._d) {
      case DDS_XTypes_TK_BOOLEAN:
        return "bool";
      case DDS_XTypes_TK_BYTE:
        return "uint8";  // IDL uint8 and octet
      case DDS_XTypes_TK_CHAR8:
        return "int8";  // IDL int8 (XTypes 1.2 has no TK_INT8)
      case DDS_XTypes_TK_INT16:
        return "int16";
      case DDS_XTypes_TK_INT32:
        return "int32";
      case DDS_XTypes_TK_INT64:
        return "int64";
      case DDS_XTypes_TK_UINT16:
        return "uint16";
      case DDS_XTypes_TK_UINT32:
        return "uint32";
      case DDS_XTypes_TK_UINT64:
        return "uint64";
      case DDS_XTypes_TK_FLOAT32:
        return "float32";
      case DDS_XTypes_TK_FLOAT64:
        return "float64";
      case DDS_XTypes_TI_STRING8_SMALL:
        return bounded("string", id._u.string_sdefn.bound);
      case DDS_XTypes_TI_STRING8_LARGE:
        return bounded("string", id._u.string_ldefn.bound);
      case DDS_XTypes_TI_PLAIN_SEQUENCE_SMALL:
        return sequence(render(*id._u.seq_sdefn.element_identifier, todo), id._u.seq_sdefn.bound);
      case DDS_XTypes_TI_PLAIN_SEQUENCE_LARGE:
        return sequence(render(*id._u.seq_ldefn.element_identifier, todo), id._u.seq_ldefn.bound);
      case DDS_XTypes_TI_PLAIN_ARRAY_SMALL:
        return array(render(*id._u.array_sdefn.element_identifier, todo),
                     id._u.array_sdefn.array_bound_seq._length,
                     id._u.array_sdefn.array_bound_seq._buffer);
      case DDS_XTypes_TI_PLAIN_ARRAY_LARGE:
        return array(render(*id._u.array_ldefn.element_identifier, todo),
                     id._u.array_ldefn.array_bound_seq._length,
                     id._u.array_ldefn.array_bound_seq._buffer);
      case DDS_XTypes_EK_COMPLETE:
        todo.push_back(&id);
        return struct_name(id);
      default:
        return fmt::format("<type identifier kind {}>", id._d);
    }
  }
  static std::string bounded(std::string base, std::uint32_t bound) {
    return bound == 0 ? base : base + "<=" + std::to_string(bound);
  }
  static std::string sequence(std::string element, std::uint32_t bound) {
    return element + (bound == 0 ? "[]" : "[<=" + std::to_string(bound) + "]");
  }
  template <class Bound>
  static std::string array(std::string element, std::uint32_t dims, const Bound* bounds) {
    if (dims != 1) return element + fmt::format("<{}-dimensional array>", dims);
    return element + "[" + std::to_string(bounds[0]) + "]";
  }

  ddsi_typeinfo_t* info_ = nullptr;
  ddsi_typemap_t* map_ = nullptr;
  std::string top_;
  Definitions definitions_;
  std::vector<std::string> problems_;
};

bool is_primitive(std::string_view type) {
  static const std::set<std::string_view> kPrimitives = {
      "bool",   "byte",  "char",   "int8",    "uint8",   "int16",  "uint16", "int32",
      "uint32", "int64", "uint64", "float32", "float64", "string", "wstring"};
  return kPrimitives.count(type) || type.rfind("string<=", 0) == 0 ||
         type.rfind("wstring<=", 0) == 0;
}

// The .msg side: sections split at the "=====" lines, "MSG: pkg/Name" naming each one after the
// first; constants (NAME=value) and comments skipped; a bare type name is of the section's
// package, as rosidl resolves it.
Definitions parse_msg(std::string_view top, std::string_view text,
                      std::vector<std::string>& problems) {
  Definitions out;
  std::string section(top);
  Fields* fields = &out[section];
  std::size_t line_no = 0;
  while (!text.empty()) {
    const auto end = text.find('\n');
    std::string line(text.substr(0, end));
    text.remove_prefix(end == std::string_view::npos ? text.size() : end + 1);
    ++line_no;
    if (const auto hash = line.find('#'); hash != std::string::npos) line.erase(hash);
    while (!line.empty() && (line.back() == ' ' || line.back() == '\t')) line.pop_back();
    if (line.empty()) continue;
    if (line.find_first_not_of('=') == std::string::npos) {
      section.clear();
      continue;
    }
    if (section.empty()) {
      if (line.rfind("MSG: ", 0) != 0) {
        problems.push_back(fmt::format("line {}: no MSG: after a separator: {}", line_no, line));
        return out;
      }
      section = line.substr(5);
      if (out.count(section)) problems.push_back("defines " + section + " twice");
      fields = &out[section];
      continue;
    }
    const auto space = line.find(' ');
    if (space == std::string::npos || line.find(' ', space + 1) != std::string::npos) {
      problems.push_back(fmt::format("line {}: not 'type name': {}", line_no, line));
      continue;
    }
    if (line.find('=', space) != std::string::npos) continue;  // a constant: NAME=value
    std::string type = line.substr(0, space);
    const auto bracket = type.find('[');
    const std::string base = type.substr(0, bracket);
    if (!is_primitive(base) && base.find('/') == std::string::npos)
      type.insert(0, section.substr(0, section.find('/') + 1));
    fields->push_back({type, line.substr(space + 1)});
  }
  return out;
}

// What differs between a definition and the IDL type it is written from, one line each.
std::vector<std::string> mismatches(const dds_topic_descriptor_t& descriptor,
                                    std::string_view ros2_name, std::string_view definition) {
  IdlTypes idl(descriptor);
  std::vector<std::string> out = idl.problems();
  const std::string top = msg_name_of_idl(descriptor.m_typename);
  std::string expected_ros2 = top;
  expected_ros2.insert(top.find('/'), "/msg");
  if (ros2_name != expected_ros2)
    out.push_back(fmt::format("named {}, the IDL type is {}", ros2_name, expected_ros2));
  const Definitions msg = parse_msg(top, definition, out);
  for (const auto& [name, idl_fields] : idl.definitions()) {
    const auto it = msg.find(name);
    if (it == msg.end()) {
      out.push_back(name + ": not defined (the IDL type uses it)");
      continue;
    }
    const Fields& msg_fields = it->second;
    for (std::size_t i = 0; i < std::max(idl_fields.size(), msg_fields.size()); ++i) {
      const std::string in_idl =
          i < idl_fields.size() ? idl_fields[i].type + " " + idl_fields[i].name : "nothing";
      const std::string in_msg =
          i < msg_fields.size() ? msg_fields[i].type + " " + msg_fields[i].name : "nothing";
      if (in_idl != in_msg)
        out.push_back(fmt::format("{} field {}: the IDL has {}, the definition {}", name, i + 1,
                                  in_idl, in_msg));
    }
  }
  for (const auto& [name, fields] : msg)
    if (!idl.definitions().count(name))
      out.push_back(name + ": defined, but the IDL type never uses it");
  return out;
}

std::string joined(const std::vector<std::string>& lines) {
  std::string s;
  for (const auto& line : lines) s += "  " + line + "\n";
  return s;
}

TEST(Ros2Schemas, EveryDefinitionMatchesItsIdlType) {
  for (const Ros2Type& type : ros2_types()) {
    const auto found = mismatches(*type.descriptor, type.ros2_name, type.definition);
    EXPECT_TRUE(found.empty()) << type.ros2_name << " (" << type.dds_type << "):\n"
                               << joined(found);
  }
}

TEST(Ros2Schemas, EveryTopicTypeHasADefinition) {
  for (const dds_topic_descriptor_t* descriptor : topic_descriptors()) {
    const Ros2Type* type = find_ros2_type(descriptor->m_typename);
    EXPECT_NE(type, nullptr) << descriptor->m_typename
                             << " is published on a topic but has no ROS 2 definition, so a "
                                "recording would leave it out";
    if (type) {
      EXPECT_EQ(type->descriptor, descriptor);
    }
  }
}

// The comparison itself can fail: a definition one edit away from the IDL is caught, naming the
// type, the field and both sides.
std::string edited(std::string text, std::string_view from, std::string_view to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

const Ros2Type& status_type() {
  const Ros2Type* t = find_ros2_type(TypeSupport<SupervisorStatus>::type_name());
  EXPECT_NE(t, nullptr);
  return *t;
}

TEST(Ros2Schemas, AFieldMissingFromTheDefinitionIsNamed) {
  const Ros2Type& t = status_type();
  const auto found =
      mismatches(*t.descriptor, t.ros2_name,
                 edited(std::string(t.definition), "string<=64 commander_subject\n", ""));
  ASSERT_FALSE(found.empty());
  EXPECT_EQ(found[0],
            "zeus_msgs/SupervisorStatus field 7: the IDL has string<=64 commander_subject, the "
            "definition uint64 commands_accepted");
}

TEST(Ros2Schemas, AWrongBoundOrderOrNestedFieldIsNamed) {
  const Ros2Type& t = status_type();
  const std::string def(t.definition);
  auto found =
      mismatches(*t.descriptor, t.ros2_name, edited(def, "string<=64 name\n", "string name\n"));
  ASSERT_EQ(found.size(), 1u) << joined(found);
  EXPECT_EQ(found[0],
            "zeus_msgs/SensorStatus field 1: the IDL has string<=64 name, the definition string "
            "name");
  found = mismatches(*t.descriptor, t.ros2_name,
                     edited(def, "bool gear_by_wire\nbool curvature_steering\n",
                            "bool curvature_steering\nbool gear_by_wire\n"));
  EXPECT_EQ(found.size(), 2u) << joined(found);
  found = mismatches(*t.descriptor, t.ros2_name, edited(def, "int32 sec\n", "int64 sec\n"));
  ASSERT_EQ(found.size(), 1u) << joined(found);
  EXPECT_EQ(found[0],
            "builtin_interfaces/Time field 1: the IDL has int32 sec, the definition int64 sec");
  found = mismatches(*t.descriptor, "zeus_msgs/msg/Status", def);
  ASSERT_EQ(found.size(), 1u) << joined(found);
  EXPECT_EQ(found[0], "named zeus_msgs/msg/Status, the IDL type is zeus_msgs/msg/SupervisorStatus");
}

}  // namespace
}  // namespace zeus::interface
