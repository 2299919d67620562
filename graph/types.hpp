// Port types and the packets that travel along edges.
//
// A port type is a named runtime tag for a C++ type. Validation compares tags, so
// mismatches are found before anything runs; at run time each packet carries its tag
// so a node reading a port gets a checked cast. A tag may belong to a family (e.g.
// every point-cloud type belongs to "Cloud"); a port declared with the family tag
// accepts any member.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>

namespace lintel::graph {

struct PortType {
  std::string_view name;
  const PortType* family = nullptr;  // nullptr for concrete types that belong to no family
  bool is_family = false;            // true for the family tag itself

  bool accepts(const PortType& other) const {
    return &other == this || (is_family && other.family == this);
  }
};

// Specialised once per C++ type with LINTEL_PORT_TYPE; the tag lives in one translation
// unit so its address identifies the type across the program.
template <class T>
const PortType& port_type();

#define LINTEL_DECLARE_PORT_TYPE(CppType) \
  template <>                             \
  const ::lintel::graph::PortType& ::lintel::graph::port_type<CppType>()

#define LINTEL_DEFINE_PORT_TYPE(CppType, Name, FamilyPtr)                  \
  template <>                                                              \
  const ::lintel::graph::PortType& ::lintel::graph::port_type<CppType>() { \
    static const ::lintel::graph::PortType tag{Name, FamilyPtr, false};    \
    return tag;                                                            \
  }

// One value on one port for one frame. `data` is never null once a node has run.
struct Packet {
  std::shared_ptr<const void> data;
  const PortType* type = nullptr;
};

// What a source says about a frame; shared by every packet of that frame.
struct FrameInfo {
  std::uint64_t seq = 0;   // 0, 1, 2, ... in source order; the executor's key
  std::int64_t frame = 0;  // frame number as the input names it (dataset frame column)
  double t = 0.0;          // seconds
  std::string source;      // input file of the frame, relative to the input given
};

// Built-in scalar type used by probe nodes and simple counters.
struct Int64Value {
  std::int64_t value = 0;
};

}  // namespace lintel::graph

LINTEL_DECLARE_PORT_TYPE(lintel::graph::Int64Value);
