#!/usr/bin/env python3
"""forge-checkpoints.py - writes the forged checkpoints of CATALOGUE (the
ck-* cases of spec/FORMATS.md section 11's "Validity"): ck.ckpt with one
field changed and its checksum line made right again, so that only the
meaning of the field is wrong; and the traces some of them continue.

Run from anywhere: python3 tests/bad-inputs/forge-checkpoints.py.  The
files are kept in git; this script says how each was made (run it again
after a change of ck.ckpt or ck.csv).
"""
import os

HERE = os.path.dirname(os.path.abspath(__file__))


def fnv1a(data, h=0xCBF29CE484222325):
    """FORMATS.md section 8's checksum (ft_checksum)."""
    for b in data:
        h ^= b
        h = (h * 0x100000001B3) & 0xFFFFFFFFFFFFFFFF
    return h


def read(name):
    with open(os.path.join(HERE, name), "rb") as f:
        return f.read()


def write(name, data):
    with open(os.path.join(HERE, name), "wb") as f:
        f.write(data)


def resum(text):
    """text with its last line, 'sum X', made right again."""
    body = text[: text.rindex(b"\nsum ") + 1]
    return body + b"sum %016x\n" % fnv1a(body)


def forge(name, *edits, base=None):
    """ck.ckpt (or base) with each (old, new) replaced once, resummed."""
    text = base if base is not None else read("ck.ckpt")
    for old, new in edits:
        assert text.count(old) >= 1, (name, old)
        text = text.replace(old, new, 1)
    write(name, resum(text))


def trace_line(trace, tap):
    """The bytes of the trace up to and with tap's line."""
    lines = trace.split(b"\n")
    return b"\n".join(lines[: tap + 2]) + b"\n"


CK = read("ck.ckpt")
CSV = read("ck.csv")
LAST = b"last 0.89473684210526316 0 0 0.27397260273972601 73\n"
TRACE = b"trace 618 b06a1e640acb210e\n"
assert LAST in CK and TRACE in CK and len(CSV) == 618 and fnv1a(CSV) == 0xB06A1E640ACB210E

# the trace moved back to tap 5 (its bytes and checksum those of tap 5's
# line), the state still tap 10's: tap 5's line is not the last observation
back = trace_line(CSV, 5)
forge("ck-trace-back.ckpt", (b"\ntap 10\n", b"\ntap 5\n"),
      (TRACE, b"trace %d %016x\n" % (len(back), fnv1a(back))))

# the trace edited (tap 10's phi), and the checkpoint's checksum of it too
edited = CSV.replace(b"10,0.89473684210526316,0,0,0.27397260273972601,73\n",
                     b"10,0.89473684210526316,0,0,0.28767123287671231,73\n")
assert edited != CSV
write("ck-edited.csv", edited)
forge("ck-trace-edited.ckpt", (TRACE, b"trace %d %016x\n" % (len(edited), fnv1a(edited))))

# the generator: all 624 words 0 (MT19937 never gets there), index 0 (no
# stream stops there), counts that disagree with the index or the taps,
# no output drawn yet but words that are not the seed's
words_start = CK.index(b"\n", CK.index(b"\nrng ") + 1) + 1
words_end = CK.index(b"\ntrace ")
zero = b"\n".join([b" ".join([b"00000000"] * 8)] * 78)
write("ck-zero-state.ckpt", resum(CK[:words_start] + zero + CK[words_end:]))
forge("ck-index0.ckpt", (b"\nrng 285 3405\n", b"\nrng 0 3405\n"))
forge("ck-count.ckpt", (b"\nrng 285 3405\n", b"\nrng 285 3406\n"))
forge("ck-count-few.ckpt", (b"\nrng 285 3405\n", b"\nrng 285 1533\n"))
forge("ck-count-huge.ckpt", (b"\nrng 285 3405\n", b"\nrng 285 18446744073709551616\n"))
forge("ck-count-negative.ckpt", (b"\nrng 285 3405\n", b"\nrng 285 -3405\n"))
forge("ck-seed.ckpt", (b"\nrng 285 3405\n", b"\nrng 624 0\n"))

# the last observation: out of range, or not what the map decides
forge("ck-mu7.ckpt", (LAST, LAST.replace(b" 0 0 ", b" 7 0 ", 1)))
forge("ck-N.ckpt", (LAST, LAST.replace(b" 73\n", b" 72\n")))
# 1/23: a fraction, but of more grains than the bottom region's 19 sites
forge("ck-mu-region.ckpt", (LAST, LAST.replace(b" 0 0 ", b" 0.043478260869565216 0 ", 1)))
forge("ck-phi-half.ckpt", (LAST, LAST.replace(b"0.27397260273972601", b"0.5")))
# R = 1/73: in range, but not the loads' (refused by the resume, before
# the longer trace ck-long.csv is cut)
forge("ck-R.ckpt", (LAST, LAST.replace(b" 0 0 ", b" 0 0.013698630136986301 ", 1)))
write("ck-long.csv", CSV + b"11,0.89473684210526316,0,0,0.27397260273972601,73\n")

# a grain in the air: the map's top row with one grain more
forge("ck-unstable.ckpt", (b"\n . \\ \\ . / \\ \\ \\ \\\n", b"\n / \\ \\ . / \\ \\ \\ \\\n"))

# the trace's bytes as the checkpoint counts them (second hostile pass of
# issue 22, rule 10): the last byte, an LF, left out (the resumed run would
# glue its next line onto tap 10's); the header edited; a line taken out
no_lf = CSV[:-1]
forge("ck-trace-no-lf.ckpt", (TRACE, b"trace %d %016x\n" % (len(no_lf), fnv1a(no_lf))))
header = CSV.replace(b"t,rho,mu,R,phi,N\n", b"t,mu,rho,R,phi,N\n", 1)
assert header != CSV
write("ck-header.csv", header)
forge("ck-trace-header.ckpt", (TRACE, b"trace %d %016x\n" % (len(header), fnv1a(header))))
lines = CSV.split(b"\n")
fewer = b"\n".join(lines[:6] + lines[7:])
write("ck-fewer.csv", fewer)
forge("ck-trace-fewer.ckpt", (TRACE, b"trace %d %016x\n" % (len(fewer), fnv1a(fewer))))

# the lines between the header and the last (third hostile pass of issue
# 22, rule 10): a NUL hole over tap 3's line (what two writers left), a
# line of garbage for tap 3's, taps 3 and 4 swapped, a CR inside tap 3's
# line, a field more on tap 3's line; each with the checkpoint's count and
# checksum made right
tap3 = lines[4]
for name, bad in (("nul", b"\0" * len(tap3)), ("garbage", b"garbage"),
                  ("cr", tap3[:2] + b"\r" + tap3[3:]), ("field", tap3 + b",1")):
    data = b"\n".join(lines[:4] + [bad] + lines[5:])
    write("ck-mid-%s.csv" % name, data)
    forge("ck-trace-mid-%s.ckpt" % name, (TRACE, b"trace %d %016x\n" % (len(data), fnv1a(data))))
swapped = b"\n".join(lines[:4] + [lines[5], lines[4]] + lines[6:])
write("ck-mid-swapped.csv", swapped)
forge("ck-trace-mid-swapped.ckpt",
      (TRACE, b"trace %d %016x\n" % (len(swapped), fnv1a(swapped))))
