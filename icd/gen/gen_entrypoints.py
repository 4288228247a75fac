#!/usr/bin/env python3
"""Writes Mosaic's entry-point tables and enum names from the Vulkan registry.

Outputs (into the output directory):
  entrypoints.h    weak declarations of every mosaic_<Command> of Vulkan 1.0-1.3
                   and of the extensions listed in extensions.py
  entrypoints.cpp  the sorted name -> function table (aliases included), the
                   extension tables, and the level of every command
  vk_names.h/.cpp  VkResult / VkStructureType / VkFormat / VkObjectType names

A command that no translation unit defines resolves to a null weak symbol, so
the proc-address queries return NULL for it instead of a do-nothing stub.
"""
import os
import sys
import xml.etree.ElementTree as ET

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import extensions  # noqa: E402

GLOBAL_COMMANDS = {
    "vkCreateInstance", "vkEnumerateInstanceExtensionProperties",
    "vkEnumerateInstanceLayerProperties", "vkEnumerateInstanceVersion",
}
NAMED_ENUMS = ["VkResult", "VkStructureType", "VkFormat", "VkObjectType"]


def text_of(elem):
    return "".join(elem.itertext())


class Command:
    def __init__(self, name, proto, params, first_type):
        self.name = name
        self.ret = proto
        self.params = params  # list of (full text, name)
        self.first_type = first_type


def parse_commands(root):
    cmds, aliases = {}, {}
    for c in root.find("commands").findall("command"):
        if c.get("api") and "vulkan" not in c.get("api").split(","):
            continue
        if c.get("alias"):
            aliases[c.get("name")] = c.get("alias")
            continue
        proto = c.find("proto")
        name = proto.find("name").text
        ret = proto.find("type").text
        params = []
        for p in c.findall("param"):
            if p.get("api") and "vulkan" not in p.get("api").split(","):
                continue
            params.append((" ".join(text_of(p).split()), p.find("name").text))
        first = c.find("param").find("type").text
        cmds[name] = Command(name, ret, params, first)
    return cmds, aliases


def level_of(cmd):
    if cmd.name in GLOBAL_COMMANDS:
        return "Global"
    if cmd.name == "vkGetInstanceProcAddr":
        return "Global"
    if cmd.first_type == "VkInstance":
        return "Instance"
    if cmd.first_type == "VkPhysicalDevice":
        return "PhysicalDevice"
    return "Device"


def main():
    xml_path, out_dir = sys.argv[1], sys.argv[2]
    root = ET.parse(xml_path).getroot()
    cmds, aliases = parse_commands(root)

    # Which version or extension brings each command.
    origin = {}  # command name -> (core version int or None, extension name or None)
    for f in root.findall("feature"):
        if f.get("api") and "vulkan" not in f.get("api").split(","):
            continue
        major, minor = f.get("number").split(".")
        ver = f"VK_MAKE_API_VERSION(0, {major}, {minor}, 0)"
        for req in f.findall("require"):
            for c in req.findall("command"):
                origin.setdefault(c.get("name"), (ver, None))
    ext_elems = {e.get("name"): e for e in root.find("extensions").findall("extension")}
    wanted = [(n, "instance") for n in extensions.INSTANCE] + [(n, "device") for n in extensions.DEVICE]
    spec_versions = {}
    protect_of = {p.get("name"): p.get("protect") for p in root.find("platforms")}
    ext_protect = {}  # wanted extension -> the macro its platform's declarations need
    ext_commands = []  # (extension, "instance" | "device", command name)
    for ext, kind in wanted:
        e = ext_elems.get(ext)
        if e is None:
            sys.exit(f"extension {ext} not in registry")
        if e.get("type") != kind:
            sys.exit(f"extension {ext} is a {e.get('type')} extension, listed as {kind}")
        if e.get("platform"):
            ext_protect[ext] = protect_of[e.get("platform")]
        for req in e.findall("require"):
            for en in req.findall("enum"):
                if en.get("name", "").endswith("_SPEC_VERSION"):
                    spec_versions[ext] = en.get("name")
            for c in req.findall("command"):
                origin.setdefault(c.get("name"), (None, ext))
                # Commands the extension always brings (not those that need
                # another extension or version too): tests check they resolve.
                if req.get("extension") is None and req.get("depends") is None and req.get("feature") is None \
                        and c.get("name") not in extensions.UNREPORTED_COMMANDS:
                    ext_commands.append((ext, kind, c.get("name")))

    def resolve(name):
        return aliases.get(name, name)

    table = []  # (api name, implementation command)
    for name in sorted(origin):
        impl = resolve(name)
        if impl not in cmds:
            continue
        table.append((name, cmds[impl]))
    impls = sorted({c.name for _, c in table})

    def mosaic_name(n):
        return "mosaic_" + n[2:]

    # Window-system commands are declared only where their platform header is in
    # use (VK_USE_PLATFORM_*_KHR); the generated table defines every such macro.
    impl_protect = {}
    for name, c in table:
        ext = origin[name][1]
        if ext in ext_protect:
            impl_protect[c.name] = ext_protect[ext]
    platform_macros = sorted(set(ext_protect.values()))

    h = ["// Generated by icd/gen/gen_entrypoints.py from vk.xml. Do not edit.",
         "#pragma once", "#include <vulkan/vulkan.h>", "",
         "// Each is defined by the file that implements it; undefined ones are null.", ""]
    for n in impls:
        c = cmds[n]
        params = ", ".join(p for p, _ in c.params)
        decl = f"extern \"C\" VKAPI_ATTR {c.ret} VKAPI_CALL {mosaic_name(n)}({params}) __attribute__((weak));"
        if n in impl_protect:
            h += [f"#ifdef {impl_protect[n]}", decl, "#endif"]
        else:
            h.append(decl)
    h += ["", "namespace mosaic {",
          "enum class EntryLevel : unsigned char { Global, Instance, PhysicalDevice, Device };",
          "struct EntryPoint {",
          "  const char* name;",
          "  PFN_vkVoidFunction function;  // null when Mosaic does not implement it",
          "  EntryLevel level;",
          "  uint32_t core_version;        // 0 when it comes from an extension",
          "  int extension;                // index into instance or device extensions, or -1",
          "};",
          "struct ExtensionEntry { VkExtensionProperties props; };",
          f"inline constexpr int kEntryPointCount = {len(table)};",
          f"inline constexpr int kInstanceExtensionCount = {len(extensions.INSTANCE)};",
          f"inline constexpr int kDeviceExtensionCount = {len(extensions.DEVICE)};",
          "extern const EntryPoint kEntryPoints[kEntryPointCount];  // sorted by name",
          "extern const VkExtensionProperties kInstanceExtensions[];",
          "extern const VkExtensionProperties kDeviceExtensions[];",
          "const EntryPoint* find_entry_point(const char* name);",
          "int find_instance_extension(const char* name);",
          "int find_device_extension(const char* name);",
          "}  // namespace mosaic", ""]

    cpp = ["// Generated by icd/gen/gen_entrypoints.py from vk.xml. Do not edit."]
    cpp += [f"#define {m}" for m in platform_macros]
    cpp += ['#include "entrypoints.h"', "#include <cstring>", "", "namespace mosaic {", ""]
    inst_idx = {n: i for i, n in enumerate(extensions.INSTANCE)}
    dev_idx = {n: i for i, n in enumerate(extensions.DEVICE)}
    cpp.append("const VkExtensionProperties kInstanceExtensions[] = {")
    for n in extensions.INSTANCE:
        cpp.append(f'  {{"{n}", {spec_versions[n]}}},')
    cpp += ["  {\"\", 0}", "};", "const VkExtensionProperties kDeviceExtensions[] = {"]
    for n in extensions.DEVICE:
        cpp.append(f'  {{"{n}", {spec_versions[n]}}},')
    cpp += ["  {\"\", 0}", "};", "", "const EntryPoint kEntryPoints[kEntryPointCount] = {"]
    for name, c in table:
        ver, ext = origin[name]
        ext_i = -1
        if ext is not None:
            ext_i = inst_idx.get(ext, dev_idx.get(ext, -1))
        cpp.append(f'  {{"{name}", reinterpret_cast<PFN_vkVoidFunction>(&{mosaic_name(c.name)}), '
                   f'EntryLevel::{level_of(c)}, {ver or 0}, {ext_i}}},')
    cpp += ["};", "",
            "const EntryPoint* find_entry_point(const char* name) {",
            "  int lo = 0, hi = kEntryPointCount - 1;",
            "  while (lo <= hi) {",
            "    int mid = (lo + hi) / 2;",
            "    int c = std::strcmp(name, kEntryPoints[mid].name);",
            "    if (c == 0) return &kEntryPoints[mid];",
            "    if (c < 0) hi = mid - 1; else lo = mid + 1;",
            "  }",
            "  return nullptr;",
            "}", "",
            "static int find_in(const VkExtensionProperties* list, int n, const char* name) {",
            "  for (int i = 0; i < n; ++i)",
            "    if (std::strcmp(list[i].extensionName, name) == 0) return i;",
            "  return -1;",
            "}",
            "int find_instance_extension(const char* name) { return find_in(kInstanceExtensions, kInstanceExtensionCount, name); }",
            "int find_device_extension(const char* name) { return find_in(kDeviceExtensions, kDeviceExtensionCount, name); }",
            "", "}  // namespace mosaic", ""]

    # Enum names.
    enums = {}
    for en in root.findall("enums"):
        if en.get("name") in NAMED_ENUMS:
            enums[en.get("name")] = [(e.get("name"), e.get("value")) for e in en.findall("enum")
                                     if e.get("value") is not None or e.get("bitpos") is not None]
    # Extension-added values.
    for e in root.find("extensions").findall("extension"):
        if e.get("supported") == "disabled":
            continue
        number = int(e.get("number"))
        for req in e.findall("require"):
            for v in req.findall("enum"):
                ext_of = v.get("extends")
                if ext_of in NAMED_ENUMS and v.get("alias") is None:
                    if v.get("offset") is not None:
                        num = int(v.get("extnumber", number))
                        val = 1000000000 + (num - 1) * 1000 + int(v.get("offset"))
                        if v.get("dir") == "-":
                            val = -val
                        enums[ext_of].append((v.get("name"), str(val)))
                    elif v.get("value") is not None:
                        enums[ext_of].append((v.get("name"), v.get("value")))
    for f in root.findall("feature"):
        for req in f.findall("require"):
            for v in req.findall("enum"):
                ext_of = v.get("extends")
                if ext_of in NAMED_ENUMS and v.get("alias") is None and v.get("offset") is not None:
                    num = int(v.get("extnumber"))
                    val = 1000000000 + (num - 1) * 1000 + int(v.get("offset"))
                    if v.get("dir") == "-":
                        val = -val
                    enums[ext_of].append((v.get("name"), str(val)))
    nh = ["// Generated by icd/gen/gen_entrypoints.py from vk.xml. Do not edit.",
          "#pragma once", "#include <vulkan/vulkan.h>", "", "namespace mosaic {"]
    nc = ["// Generated by icd/gen/gen_entrypoints.py from vk.xml. Do not edit.",
          '#include "vk_names.h"', "", "namespace mosaic {"]
    for en in NAMED_ENUMS:
        short = en[2:]
        nh.append(f"const char* name_of({en} v);  // \"?\" when unknown")
        nc.append(f"const char* name_of({en} v) {{")
        nc.append("  switch (static_cast<long long>(v)) {")
        seen = set()
        for name, val in enums[en]:
            if val in seen:
                continue
            seen.add(val)
            nc.append(f'    case {val}: return "{name}";')
        nc += ["    default: return \"?\";", "  }", "}"]
        del short
    nh += ["}  // namespace mosaic", ""]
    nc += ["}  // namespace mosaic", ""]

    # For tests: every command of every exposed extension.
    xh = ["// Generated by icd/gen/gen_entrypoints.py from vk.xml. Do not edit.",
          "// The commands each extension Mosaic exposes always brings.", "#pragma once", "",
          "struct MosaicExtensionCommand {", "  const char* extension;", "  bool device_extension;",
          "  const char* command;", "};", "inline constexpr MosaicExtensionCommand kMosaicExtensionCommands[] = {"]
    for ext, kind, name in ext_commands:
        xh.append(f'    {{"{ext}", {"true" if kind == "device" else "false"}, "{name}"}},')
    xh += ["};", "", "// Every command of Vulkan 1.0-1.3: a 1.3 device must resolve them all.",
           "// level: 0 global, 1 instance (VkInstance / VkPhysicalDevice first), 2 device.",
           "struct MosaicCoreCommand {", "  const char* command;", "  int level;", "};",
           "inline constexpr MosaicCoreCommand kMosaicCoreCommands[] = {"]
    for name in sorted(n for n, (ver, ext) in origin.items() if ver is not None):
        first = cmds[resolve(name)].first_type
        level = 0 if name in GLOBAL_COMMANDS else 1 if first in ("VkInstance", "VkPhysicalDevice") else 2
        xh.append(f'    {{"{name}", {level}}},')
    xh += ["};", ""]

    os.makedirs(out_dir, exist_ok=True)
    for fname, lines in (("entrypoints.h", h), ("entrypoints.cpp", cpp),
                         ("vk_names.h", nh), ("vk_names.cpp", nc), ("extension_commands.h", xh)):
        path = os.path.join(out_dir, fname)
        text = "\n".join(lines)
        if os.path.exists(path) and open(path).read() == text:
            continue
        with open(path, "w") as fp:
            fp.write(text)


if __name__ == "__main__":
    main()
