#!/usr/bin/env python3
"""Writes the generated seeds of fuzz/corpus/fuzz_mask and fuzz/corpus/fuzz_structure (small TIFF
stacks and raw masks in the layouts read_mask_tiff supports, excerpts of PDB 1TUB as PDB and mmCIF).
The other seeds are copies (scenes/*.toml, scenes/data/*.csv, tests/data/cell-mask.tif) or written by
hand. Run from the repository root:

    python3 fuzz/make_seeds.py [../shared/data/1tub.pdb]
"""
import os
import struct
import sys

OUT = "fuzz/corpus"


def write(target, name, data):
    path = os.path.join(OUT, target, name)
    with open(path, "wb") as f:
        f.write(data)


# ---------------------------------------------------------------- TIFF
def packbits(data, row_bytes):
    """Literal runs only, row by row (libtiff decodes a scanline at a time)."""
    out = bytearray()
    for r in range(0, len(data), row_bytes):
        row = data[r:r + row_bytes]
        for i in range(0, len(row), 128):
            chunk = row[i:i + 128]
            out.append(len(chunk) - 1)
            out += chunk
    return bytes(out)


def tiff(pages, bits=8, tile=None, big_endian=False, compression=1, sampleformat=True, bigtiff=False):
    """pages: list of (w, h, values row-major). Strips (one per page) or tiles of `tile` pixels."""
    e = ">" if big_endian else "<"
    body = bytearray()
    head = (b"MM" if big_endian else b"II") + (struct.pack(e + "HHHQ", 43, 8, 0, 0) if bigtiff
                                                 else struct.pack(e + "HI", 42, 0))
    off0 = len(head)

    def pack_samples(vals, w):
        if bits == 1:
            rows = []
            for y in range(len(vals) // w):
                row = vals[y * w:(y + 1) * w]
                b = bytearray((w + 7) // 8)
                for x, v in enumerate(row):
                    if v:
                        b[x // 8] |= 0x80 >> (x % 8)
                rows.append(bytes(b))
            return b"".join(rows)
        fmt = {8: "B", 16: "H", 32: "I"}[bits]
        return struct.pack(e + fmt * len(vals), *vals)

    ifds = []
    for (w, h, vals) in pages:
        chunks = []
        if tile:
            tw, th = tile
            for y0 in range(0, h, th):
                for x0 in range(0, w, tw):
                    t = []
                    for y in range(th):
                        for x in range(tw):
                            yy, xx = y0 + y, x0 + x
                            t.append(vals[yy * w + xx] if yy < h and xx < w else 0)
                    chunks.append(pack_samples(t, tw))
        else:
            chunks.append(pack_samples(vals, w))
        if compression == 32773:
            row_bytes = (tile[0] if tile else w) * max(bits, 8) // 8
            chunks = [packbits(c, row_bytes) for c in chunks]
        offsets = []
        for c in chunks:
            offsets.append(off0 + len(body))
            body += c
            if len(body) % 2:
                body += b"\0"
        ifds.append((w, h, offsets, [len(c) for c in chunks]))
    # IFDs after the data
    out = bytearray(head) + body
    entry_fmt = e + ("HHQQ" if bigtiff else "HHII")
    count_fmt, next_fmt = (e + "Q", e + "Q") if bigtiff else (e + "H", e + "I")
    long_type = 16 if bigtiff else 4
    first_ifd_pos = None
    prev_next_pos = None
    for (w, h, offsets, counts) in ifds:
        if len(out) % 2:
            out += b"\0"
        # arrays of offsets/counts stored out of line when more than one
        def array(vals):
            nonlocal out
            if len(vals) == 1:
                return vals[0]
            pos = len(out)
            out += struct.pack(e + ("Q" if bigtiff else "I") * len(vals), *vals)
            return pos
        off_val, cnt_val = array(offsets), array(counts)
        tags = [(256, 4, 1, w), (257, 4, 1, h), (258, 3, 1, bits), (259, 3, 1, compression), (262, 3, 1, 1),
                (277, 3, 1, 1)]
        if tile:
            tags += [(322, 3, 1, tile[0]), (323, 3, 1, tile[1]), (324, long_type, len(offsets), off_val),
                     (325, long_type, len(counts), cnt_val)]
        else:
            tags += [(273, long_type, 1, off_val), (278, 4, 1, h), (279, long_type, 1, cnt_val)]
        if sampleformat:
            tags.append((339, 3, 1, 1))
        tags.sort()
        if len(out) % 2:
            out += b"\0"
        pos = len(out)
        if first_ifd_pos is None:
            first_ifd_pos = pos
        else:
            struct.pack_into(next_fmt, out, prev_next_pos, pos)
        out += struct.pack(count_fmt, len(tags))
        for (tag, typ, n, val) in tags:
            if bigtiff:
                out += struct.pack(entry_fmt, tag, typ, n, val)
            else:
                # a SHORT value sits in the first two bytes of the value field
                if typ == 3 and n == 1:
                    out += struct.pack(e + "HHIHH", tag, typ, n, val, 0)
                else:
                    out += struct.pack(entry_fmt, tag, typ, n, val)
        prev_next_pos = len(out)
        out += struct.pack(next_fmt, 0)
    struct.pack_into(e + ("Q" if bigtiff else "I"), out, 8 if bigtiff else 4, first_ifd_pos)
    return bytes(out)


def blob(w, h, z, inside=1, outside=0, other=None):
    vals = []
    for y in range(h):
        for x in range(w):
            r = ((x - w / 2) ** 2 + (y - h / 2) ** 2) ** 0.5
            v = inside if r < min(w, h) / 3 + z else outside
            if other is not None and x < w // 4:
                v = other
            vals.append(v)
    return vals


def masks():
    t = "fuzz_mask"
    # byte 0: bits 0-1 label (0 = binary), bit 2 raw
    write(t, "strip8-binary-2pages.tif", b"\x00" + tiff([(12, 9, blob(12, 9, z, 255)) for z in range(2)]))
    write(t, "strip1-bit.tif", b"\x00" + tiff([(13, 5, blob(13, 5, 0, 1))], bits=1))
    write(t, "strip16-label2.tif", b"\x02" + tiff([(10, 6, blob(10, 6, z, 2, 1, 3)) for z in range(3)], bits=16))
    write(t, "strip32-label3-bigendian.tif",
          b"\x03" + tiff([(7, 7, blob(7, 7, 0, 3, 0, 70000))], bits=32, big_endian=True))
    write(t, "tiled8-edge-tiles.tif", b"\x00" + tiff([(20, 18, blob(20, 18, z, 1)) for z in range(2)], tile=(16, 16)))
    write(t, "tiled16-label1.tif", b"\x01" + tiff([(17, 17, blob(17, 17, 0, 1, 0, 2))], bits=16, tile=(16, 16)))
    write(t, "packbits8.tif", b"\x00" + tiff([(9, 4, blob(9, 4, 0, 255))], compression=32773))
    write(t, "bigtiff8.tif", b"\x00" + tiff([(8, 8, blob(8, 8, 0, 1))], bigtiff=True))
    write(t, "no-sampleformat-label1.tif", b"\x01" + tiff([(6, 6, blob(6, 6, 0, 1, 0, 5))], sampleformat=False))
    write(t, "not-binary.tif", b"\x00" + tiff([(6, 6, blob(6, 6, 0, 1, 0, 5))]))
    write(t, "pages-differ.tif", b"\x00" + tiff([(6, 6, blob(6, 6, 0, 1)), (5, 6, blob(5, 6, 0, 1))]))
    # raw: byte 1 = size_x - 1, byte 2 = size_y - 1, then x fastest
    write(t, "raw-4x3x2.raw", bytes([0x04, 3, 2]) + bytes(blob(4, 3, 0, 1) + blob(4, 3, 1, 1)))
    write(t, "raw-label2-5x2x1.raw", bytes([0x06, 4, 1]) + bytes(blob(5, 2, 0, 2, 1, 3)))


# ---------------------------------------------------------------- structures
def pdb_atoms(lines, chain, n, ca_only=False, first_residue=None):
    out = []
    for l in lines:
        if not l.startswith("ATOM") or l[21] != chain:
            continue
        if ca_only and l[12:16] != " CA ":
            continue
        if first_residue is not None and int(l[22:26]) < first_residue:
            continue
        out.append(l)
        if len(out) >= n:
            break
    return out


def cif_from_pdb(lines, name):
    rows = []
    serial = 0
    for l in lines:
        if not (l.startswith("ATOM") or l.startswith("HETATM")):
            continue
        serial += 1
        atom = l[12:16].strip()
        alt = l[16].strip() or "."
        res = l[17:20].strip()
        chain = l[21]
        seq = int(l[22:26])
        x, y, z = float(l[30:38]), float(l[38:46]), float(l[46:54])
        occ = float(l[54:60] or 1)
        b = float(l[60:66] or 0)
        el = l[76:78].strip() or atom[0]
        group = "ATOM" if l.startswith("ATOM") else "HETATM"
        q = '"%s"' % atom if "'" in atom else atom
        rows.append(f"{group} {serial} {el} {q} {alt} {res} {chain} 1 {seq} ? {x:.3f} {y:.3f} {z:.3f} {occ:.2f} "
                    f"{b:.2f} {seq} {res} {chain} {q} 1")
    head = [f"data_{name}", "#", "_cell.length_a 1.000", "_cell.length_b 1.000", "_cell.length_c 1.000",
            "_cell.angle_alpha 90", "_cell.angle_beta 90", "_cell.angle_gamma 90", "#", "loop_"]
    cols = ["group_PDB", "id", "type_symbol", "label_atom_id", "label_alt_id", "label_comp_id", "label_asym_id",
            "label_entity_id", "label_seq_id", "pdbx_PDB_ins_code", "Cartn_x", "Cartn_y", "Cartn_z", "occupancy",
            "B_iso_or_equiv", "auth_seq_id", "auth_comp_id", "auth_asym_id", "auth_atom_id", "pdbx_PDB_model_num"]
    return "\n".join(head + ["_atom_site." + c for c in cols] + rows + ["#", ""])


def structures(pdb_path):
    t = "fuzz_structure"
    with open(pdb_path) as f:
        lines = f.read().splitlines()
    header = [l for l in lines if l[:6] in ("HEADER", "CRYST1", "SCALE1", "SCALE2", "SCALE3")]
    het = [l for l in lines if l.startswith("HETATM")][:6]
    a, b = pdb_atoms(lines, "A", 60), pdb_atoms(lines, "B", 60)
    two = header + a + ["TER"] + b + ["TER"] + het + ["END", ""]
    write(t, "1tub-excerpt.pdb", b"p" + "\n".join(two).encode())
    write(t, "1tub-excerpt.cif", b"c" + cif_from_pdb(two, "1TUB").encode())
    ca = pdb_atoms(lines, "A", 150, ca_only=True) + ["TER"] + pdb_atoms(lines, "B", 150, ca_only=True) + ["END", ""]
    write(t, "1tub-ca-150.pdb", b"p" + "\n".join(ca).encode())
    one = pdb_atoms(lines, "A", 30) + ["END", ""]
    write(t, "one-chain.pdb", b"p" + "\n".join(one).encode())
    # two models, an alternative location, a hydrogen and a water
    alt = []
    for l in pdb_atoms(lines, "B", 8):
        alt.append(l[:16] + "A" + l[17:])
        alt.append(l[:16] + "B" + l[17:30] + "%8.3f" % (float(l[30:38]) + 0.5) + l[38:])
    extra = ["ATOM    999  H   GLY A   1      10.000  10.000  10.000  1.00  0.00           H",
             "HETATM 1000  O   HOH W   1       5.000   5.000   5.000  1.00  0.00           O"]
    models = (["MODEL        1"] + pdb_atoms(lines, "A", 12) + alt + extra + ["ENDMDL", "MODEL        2"] +
              pdb_atoms(lines, "A", 4) + ["ENDMDL", "END", ""])
    write(t, "models-altloc-water.pdb", b"p" + "\n".join(models).encode())
    write(t, "models-altloc-water.cif", b"c" + cif_from_pdb(models[1:13] + alt + extra, "alt").encode())


if __name__ == "__main__":
    masks()
    structures(sys.argv[1] if len(sys.argv) > 1 else "../shared/data/1tub.pdb")
