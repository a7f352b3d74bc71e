"""read_png(path): an 8-bit, non-interlaced PNG as (width, height, channels, rows), each row a
bytearray of width * channels bytes. For the CLI tests that look at pixels (python3 only)."""
import struct
import zlib


def read_png(path):  # 8-bit, not interlaced: (width, height, channels, rows)
    d = open(path, "rb").read()
    i, idat = 8, b""
    while i < len(d):
        (n,) = struct.unpack(">I", d[i : i + 4])
        t, c = d[i + 4 : i + 8], d[i + 8 : i + 8 + n]
        i += 12 + n
        if t == b"IHDR":
            w, h, bits, ctype, _, _, lace = struct.unpack(">IIBBBBB", c)
        elif t == b"IDAT":
            idat += c
    assert bits == 8 and lace == 0, (path, bits, lace)
    ch = {0: 1, 2: 3, 4: 2, 6: 4}[ctype]
    raw, stride, rows, prev, p = zlib.decompress(idat), w * ch, [], bytearray(w * ch), 0
    for _ in range(h):
        f, line = raw[p], bytearray(raw[p + 1 : p + 1 + stride])
        p += 1 + stride
        for x in range(stride):
            a = line[x - ch] if x >= ch else 0
            b, c = prev[x], (prev[x - ch] if x >= ch else 0)
            if f == 1: line[x] = (line[x] + a) & 255
            elif f == 2: line[x] = (line[x] + b) & 255
            elif f == 3: line[x] = (line[x] + (a + b) // 2) & 255
            elif f == 4:
                pa, pb, pc = abs(b - c), abs(a - c), abs(a + b - 2 * c)
                line[x] = (line[x] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        rows.append(line)
        prev = line
    return w, h, ch, rows
