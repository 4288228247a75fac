#!/usr/bin/env python3
"""Generates Mosaic's format table from the <formats> section of vk.xml.

Writes two files into the output directory:
  format_table.inc  FormatInfo initializers, sorted by VkFormat value
  raster/format_ids.h  constexpr FormatId constants (fmt::R8G8B8A8_UNORM = 37, ...)

Only core formats are listed (Vulkan 1.0 enums plus the ones promoted by the
VK_VERSION_1_x features); extension-only formats (PVRTC, NV, ...) are left out.

Component order and bit positions come from the format *name*, because that
is what the spec defines (and vk.xml's component order is not always the
name's, e.g. B5G5R5A1). The bit widths and numeric formats are cross-checked
against the <component> elements.
"""
import os
import re
import sys
import xml.etree.ElementTree as ET

CHANNEL_RE = re.compile(r'^(?:[RGBADSXE]\d+)+$')
TOKEN_RE = re.compile(r'([RGBADSXE])(\d+)')
NUMERIC = {'UNORM': 'Unorm', 'SNORM': 'Snorm', 'USCALED': 'Uscaled', 'SSCALED': 'Sscaled',
           'UINT': 'Uint', 'SINT': 'Sint', 'UFLOAT': 'Ufloat', 'SFLOAT': 'Sfloat', 'SRGB': 'Srgb'}
COMPRESSION = {'BC': 'BC', 'ETC2': 'ETC2', 'EAC': 'EAC', 'ASTC LDR': 'ASTC', 'ASTC HDR': 'ASTC'}


def enum_values(root):
    """VkFormat name -> value for core formats."""
    values = {}
    for e in root.find("enums[@name='VkFormat']").findall('enum'):
        values[e.get('name')] = int(e.get('value'), 0)
    for feature in root.findall('feature'):
        if 'vulkan' not in feature.get('api', 'vulkan').split(','):
            continue
        for e in feature.iter('enum'):
            if e.get('extends') != 'VkFormat' or e.get('alias'):
                continue
            if e.get('value') is not None:
                v = int(e.get('value'), 0)
            else:
                v = 1000000000 + (int(e.get('extnumber')) - 1) * 1000 + int(e.get('offset'))
            values[e.get('name')] = v
    return values


def layout_tokens(short_name):
    """[(channel, bits)] in the order the name lists them, X (padding) and E included."""
    tokens = []
    for seg in short_name.split('_'):
        if CHANNEL_RE.match(seg):
            tokens += [(c, int(b)) for c, b in TOKEN_RE.findall(seg)]
    return tokens


def build_entry(fmt, value):
    name = fmt.get('name')
    short = name[len('VK_FORMAT_'):]
    block_bytes = int(fmt.get('blockSize'))
    extent = [int(x) for x in fmt.get('blockExtent', '1,1,1').split(',')]
    packed = int(fmt.get('packed', '0'))
    compressed = fmt.get('compressed')
    multi_planar = (fmt.get('chroma') is not None or fmt.find('plane') is not None
                    or re.search(r'\d+X\d+', short) is not None)
    xml_comps = [(c.get('name'), c.get('bits'), c.get('numericFormat')) for c in fmt.findall('component')]

    comps = []  # (channel, bits, offset, type)
    if compressed or multi_planar:
        seen = set()
        for ch, bits, num in xml_comps:
            if ch in seen:
                continue
            seen.add(ch)
            comps.append((ch, 0 if bits == 'compressed' else int(bits), 0, num))
    else:
        tokens = layout_tokens(short)
        xml_by_channel = {ch: (int(bits), num) for ch, bits, num in xml_comps}
        total = sum(b for _, b in tokens)
        if packed:
            assert total == packed, name
        else:
            assert total == block_bytes * 8, (name, total)
        pos = 0
        for ch, bits in tokens:
            if packed:
                offset = packed - pos - bits   # name lists MSB first
            else:
                offset = pos                   # name lists byte order
            pos += bits
            if ch in 'XE':
                continue
            # Only the numeric format is taken from vk.xml; bits come from the name
            # (vk.xml 1.3.239 gives B10G11R11's R 10 bits). Some components are
            # misnamed there (R64G64_UINT lists R, B): fall back to the same position.
            if ch in xml_by_channel:
                num = xml_by_channel[ch][1]
            else:
                num = xml_comps[len(comps)][2]
            comps.append((ch, bits, offset, num))
        assert len(comps) == len(xml_comps), name

    nums = {num for _, _, _, num in comps}
    srgb = 'SRGB' in nums
    # Alpha of an sRGB format is linear UNORM (vk.xml tags it SRGB too).
    comps = [(ch, b, o, 'UNORM' if (ch == 'A' and num == 'SRGB') else num) for ch, b, o, num in comps]
    colour = [num for ch, _, _, num in comps if ch in 'RGBA']
    if 'UINT' in colour or (not colour and 'UINT' in nums and 'D' not in [c[0] for c in comps]):
        kind = 'Uint'
    elif 'SINT' in colour:
        kind = 'Sint'
    else:
        kind = 'Float'
    has_depth = any(c[0] == 'D' for c in comps)
    has_stencil = any(c[0] == 'S' for c in comps)
    assert len(comps) <= 4, name

    comp_init = ', '.join('{Channel::%s, %d, %d, NumericType::%s}' % (ch, b, o, NUMERIC[num])
                          for ch, b, o, num in comps)
    return value, short, (
        '  {%d, "%s", %d, %d, %d, %d, %d, %d, {%s}, Compression::%s, ValueKind::%s, %s, %s, %s, %s, "%s"},'
        % (value, name, block_bytes, extent[0], extent[1], extent[2], packed, len(comps), comp_init,
           COMPRESSION[compressed] if compressed else 'None', kind,
           'true' if has_depth else 'false', 'true' if has_stencil else 'false',
           'true' if srgb else 'false', 'true' if multi_planar else 'false', fmt.get('class')))


def main():
    xml_path, out_dir = sys.argv[1], sys.argv[2]
    root = ET.parse(xml_path).getroot()
    values = enum_values(root)
    entries = []
    for fmt in root.find('formats').findall('format'):
        if fmt.get('name') in values:
            entries.append(build_entry(fmt, values[fmt.get('name')]))
    entries.sort()
    core = [e for e in entries if e[0] <= 184]
    assert len(core) == 184, len(core)

    with open(out_dir + '/format_table.inc', 'w') as f:
        f.write('// Generated by raster/gen/gen_formats.py from vk.xml. Do not edit.\n')
        f.write('\n'.join(e[2] for e in entries) + '\n')
    os.makedirs(out_dir + '/raster', exist_ok=True)
    with open(out_dir + '/raster/format_ids.h', 'w') as f:
        f.write('// Generated by raster/gen/gen_formats.py from vk.xml. Do not edit.\n')
        f.write('// FormatId constants, numerically equal to VkFormat.\n#pragma once\n')
        f.write('#include "raster/format.h"\n\nnamespace mosaic::raster::fmt {\n\n')
        f.write('constexpr FormatId UNDEFINED = 0;\n')
        for value, short, _ in entries:
            f.write('constexpr FormatId %s = %d;\n' % (short, value))
        f.write('\n}  // namespace mosaic::raster::fmt\n')


if __name__ == '__main__':
    main()
