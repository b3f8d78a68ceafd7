#!/usr/bin/env python3
"""frictris.py: the friction Tetris model (spec/MODEL.md R1-R13) in plain Python.

A worked example for implementers, written from spec/ alone: spec/MODEL.md
for the rules, spec/FORMATS.md for the files.  Comments cite the rule that
each piece of code implements.  It is meant to be read next to the spec, and
it reproduces frictris's outputs bit for bit (Python floats are binary64 and
every operation on loads is done in the order of R10).

    python3 frictris.py run SCENE --trace TRACE --map MAP [--draws DRAWS]
    python3 frictris.py loads MAP W_C Q OUT

Exit status 0 on success, 2 on bad input or usage (one line on stderr).
Standard library only.
"""

import argparse
import math
import os
import re
import struct
import sys

# ---------------------------------------------------------------------------
# Bad input (FORMATS.md section 6): one line on stderr, exit status 2.


class BadInput(Exception):
    pass


def refuse(where, text):
    raise BadInput(f"{where}: error: {text}")


# ---------------------------------------------------------------------------
# Numbers (FORMATS.md section 0).

INTEGER = re.compile(r"[0-9]+\Z")
DECIMAL = re.compile(r"([0-9]+\.?[0-9]*|\.[0-9]+)([eE][+-]?[0-9]+)?\Z")
HEXADECIMAL = re.compile(r"0[xX]([0-9a-fA-F]+\.?[0-9a-fA-F]*|\.[0-9a-fA-F]+)([pP][+-]?[0-9]+)?\Z")


def parse_integer(where, text, low, high):
    """Decimal digits only: no sign, space, fraction or exponent."""
    if not INTEGER.match(text):
        refuse(where, f"{text!r}: not an integer (decimal digits only)")
    value = int(text)
    if not low <= value <= high:
        refuse(where, f"{text}: out of range, must be an integer in [{low}, {high}]")
    return value


def parse_real(where, text, low, high, allow_inf=False):
    """A decimal or C99 hexadecimal number, rounded to the nearest binary64."""
    if allow_inf and text == "inf":
        return math.inf
    if text[:1] in ("+", "-"):
        refuse(where, f"{text}: a sign is not allowed (negative values are not allowed)")
    if DECIMAL.match(text):
        value, mantissa = float(text), re.split("[eE]", text)[0]
    elif HEXADECIMAL.match(text):
        value, mantissa = float.fromhex(text), re.split("[pP]", text[2:])[0]
    else:
        refuse(where, f"{text!r}: not a number")
    if value == math.inf:
        refuse(where, f"{text}: too large for binary64")
    if value == 0 and re.search("[1-9a-fA-F]", mantissa):
        refuse(where, f"{text}: underflows to 0")
    if not low <= value <= high:
        refuse(where, f"{text}: out of range [{low}, {high}]")
    return value


def format_g17(v):
    """C's "%.17g" (Python's %-formatting follows C here)."""
    return "%.17g" % v


def format_a(v):
    """C's "%a" as glibc prints a double (FORMATS.md sections 4 and 9)."""
    if v == math.inf:
        return "inf"
    bits = struct.unpack("<Q", struct.pack("<d", v))[0]
    sign = "-" if bits >> 63 else ""
    biased, fraction = (bits >> 52) & 0x7FF, bits & ((1 << 52) - 1)
    if biased == 0 and fraction == 0:
        return sign + "0x0p+0"
    if biased == 0:                      # subnormal: 0x0.<fraction>p-1022
        lead, exponent = "0", -1022
    else:
        lead, exponent = "1", biased - 1023
    digits = ("%013x" % fraction).rstrip("0")
    return f"{sign}0x{lead}{'.' + digits if digits else ''}p{exponent:+d}"


# ---------------------------------------------------------------------------
# Text files (FORMATS.md section 0): printable ASCII in LF-ended lines.


def read_lines(path, cap):
    try:
        with open(path, "rb") as f:
            data = f.read(cap + 1)
    except OSError as e:
        refuse(path, f"cannot read: {e.strerror}")
    if len(data) > cap:
        refuse(path, f"larger than {cap} bytes")
    line, column = 1, 1
    for byte in data:
        if byte == 0x0A:
            line, column = line + 1, 1
            continue
        if byte == 0x0D:
            refuse(f"{path}:{line}:{column}", "a carriage return (CRLF line endings are not allowed)")
        if byte == 0x09:
            refuse(f"{path}:{line}:{column}", "a tab (whitespace is the space character only)")
        if not 0x20 <= byte <= 0x7E:
            refuse(f"{path}:{line}:{column}", f"byte 0x{byte:02x} is not printable ASCII")
        column += 1
    lines = data.decode("ascii").split("\n")
    if lines[-1] == "":                   # the last line's LF (it may lack one)
        lines.pop()
    return lines


# ---------------------------------------------------------------------------
# R6 Randomness: MT19937 seeded as gsl_rng_set, and the primitives U, I(n),
# coin.  With a draw log (FORMATS.md section 7) every raw output is recorded
# with its purpose: `why` is (purpose, tap, step, grain), and `outcome` a
# function that spells what the drawn value decided.


class Stream:
    def __init__(self, seed, log=None):
        mt = [seed]
        for i in range(1, 624):
            mt.append((1812433253 * (mt[i - 1] ^ (mt[i - 1] >> 30)) + i) & 0xFFFFFFFF)
        self.mt, self.next_word = mt, 624
        self.used = 0                     # raw outputs so far (the draw log's index)
        self.log = log

    def twist(self):
        mt = self.mt
        for k in range(624):
            y = (mt[k] & 0x80000000) | (mt[(k + 1) % 624] & 0x7FFFFFFF)
            mt[k] = mt[(k + 397) % 624] ^ (y >> 1) ^ (0x9908B0DF if y & 1 else 0)
        self.next_word = 0

    def raw(self):
        if self.next_word == 624:
            self.twist()
        y = self.mt[self.next_word]
        self.next_word += 1
        y ^= y >> 11
        y ^= (y << 7) & 0x9D2C5680
        y ^= (y << 15) & 0xEFC60000
        y ^= y >> 18
        self.used += 1
        return y

    def record(self, raw, primitive, why, outcome):
        purpose, tap, step, grain = why
        self.log.write(f"D {self.used - 1} {raw} {primitive} {purpose} {tap} {step} {grain} -> {outcome}\n")

    def uniform(self, why, outcome):
        """U(): raw / 2^32, a double in [0, 1) (exact)."""
        raw = self.raw()
        u = raw / 4294967296.0
        if self.log:
            self.record(raw, "U", why, outcome(u))
        return u

    def coin(self, why, outcome):
        """coin(): U() < 0.5, i.e. raw < 2^31."""
        raw = self.raw()
        heads = raw < 2147483648
        if self.log:
            self.record(raw, "coin", why, outcome(heads))
        return heads

    def index(self, n, why, outcome):
        """I(n): k = floor(raw / floor((2^32 - 1) / n)), drawn again until k < n."""
        scale = 0xFFFFFFFF // n
        while True:
            raw = self.raw()
            k = raw // scale
            if k < n:
                if self.log:
                    self.record(raw, f"I({n})", why, outcome(k))
                return k
            if self.log:
                self.record(raw, f"I({n})", why, f"rejected (k={k} >= n), drawn again")


# The outcomes the draw log spells (FORMATS.md section 7).
def a_or_b(heads): return "A" if heads else "B"
def dl_or_dr(heads): return "DL" if heads else "DR"
def grain_k(k): return f"grain {k}"
def left_or_right(u): return "left" if u < 0.5 else "right"
def turn_or_not(u): return "turn if 3 free and admissible" if u < 0.5 else "no turn"
def unused(u): return "unused (grain frozen)"


# ---------------------------------------------------------------------------
# R1-R2 The lattice, padded.  Positions are cells of a flat list, row by row:
# cell (x, y) is (y + 2) * stride + (x + 2), with two rows and two columns of
# padding on every side, so that every position this program looks at (a
# site's neighbours, their axis neighbours, R9's candidates) is a cell and
# needs no bounds check.  A cell holds EMPTY, A or B for a site and OUTSIDE
# for everything else (padding, and the positions with x + y odd, which no
# site ever looks at: R1).  Cells ascend in site order (y, then x).

EMPTY, A, B, OUTSIDE = 0, 1, 2, 3
OTHER = (None, B, A)                      # the other orientation (a turn)
LETTER = {A: "A", B: "B"}
PAD = 2
NO_GRAIN = -1                             # admissible(s, o, no grain), R4

# R9/R10 obstacles other than grains (a grain is its cell, >= 0).  The floor,
# the walls and U are the last slots of the load array of R10 (Python's
# negative indices), so that "X receives v" is `load[X] += v` for all.
FLOOR, WALL_LEFT, WALL_RIGHT, UNSUPPORTED, NONE = -1, -2, -3, -4, -5
MAX_SIDE, MAX_SITES = 1048576, 16777216   # R1's caps


class Model:
    def __init__(self, width, height, w_c=math.inf, q=0.5, p_up=0.5, schedule="tap"):
        self.L, self.H = L, H = width, height
        self.w_c, self.q, self.p_up, self.schedule = w_c, q, p_up, schedule
        self.stride = stride = 2 * L - 1 + 2 * PAD
        self.UL, self.UR = stride - 1, stride + 1          # (x-1, y+1), (x+1, y+1)
        self.DL, self.DR = -stride - 1, -stride + 1        # (x-1, y-1), (x+1, y-1)
        self.neighbours = (self.UL, self.UR, self.DL, self.DR)
        # R2: the o-axis neighbours, the lower first (R9 case 5 prefers it):
        # DL and UR for A, DR and UL for B.  The lower one is the axis direction.
        self.axis = (None, (self.DL, self.UR), (self.DR, self.UL))
        self.cell = [OUTSIDE] * ((H + 2 * PAD) * stride)
        self.rows = []                                     # R1: the sites of each row
        for y in range(H):
            row = [self.at(x, y) for x in range(y % 2, 2 * L - 1, 2)]
            for c in row:
                self.cell[c] = EMPTY
            self.rows.append(row)
        self.sites = [c for row in self.rows for c in row] # site order
        self.row1 = self.at(-PAD, 1)                       # cells below it are in row 0 or lower
        # R12: the bottom region, rows 0 <= y < max(1, floor(H/4)): cells below region_end.
        region_rows = max(1, H // 4)
        self.region_end = self.at(-PAD, region_rows)
        self.region_sites = [c for row in self.rows[:region_rows] for c in row]
        self.grain_at = [NO_GRAIN] * len(self.cell)        # grain number of each cell
        self.site_of = []                                  # cell of each grain number
        self.rng = None
        self.log = None

    def at(self, x, y):
        return (y + PAD) * self.stride + x + PAD

    def xy(self, c):
        y, x = divmod(c, self.stride)
        return x - PAD, y - PAD

    # -- R3-R4 Admissibility ------------------------------------------------

    def admissible(self, s, o, g):
        """R4: admissible(s, o, g); g is the cell of the grain itself, or NO_GRAIN."""
        cell = self.cell
        if cell[s] != EMPTY and s != g:    # 1-2: a site, empty or holding g
            return False                   # (OUTSIDE is not EMPTY: not a site)
        lower, upper = self.axis[o]        # 3: no other o-grain at an o-axis neighbour
        if cell[s + lower] == o and s + lower != g:
            return False
        if cell[s + upper] == o and s + upper != g:
            return False
        return True

    # -- Changes to the configuration (and their E records, FORMATS.md 7) --

    def event(self, what, g):
        if self.log:
            x, y = self.xy(self.site_of[g])
            self.log.write(f"E {what} {g} -> {x} {y} {LETTER[self.cell[self.site_of[g]]]}\n")

    def place(self, s, o):
        g = len(self.site_of)
        self.cell[s], self.grain_at[s] = o, g
        self.site_of.append(s)
        return g

    def move_grain(self, g, s, what):
        old = self.site_of[g]
        self.cell[s], self.cell[old] = self.cell[old], EMPTY
        self.grain_at[s], self.grain_at[old] = g, NO_GRAIN
        self.site_of[g] = s
        self.event(what, g)

    def turn_grain(self, g):
        c = self.site_of[g]
        self.cell[c] = OTHER[self.cell[c]]
        self.event("turn", g)

    def renumber(self):
        """Number the grains 0..N-1 in site order (R11(a); also a map as read)."""
        self.site_of = [c for c in self.sites if self.cell[c] != EMPTY]
        for g, c in enumerate(self.site_of):
            self.grain_at[c] = g

    # -- R7 Falling ---------------------------------------------------------

    def fall(self, g, tap, step):
        """R7: fall(g); returns the number of steps g fell."""
        steps = 0
        while True:
            c = self.site_of[g]
            o = self.cell[c]
            dl = self.admissible(c + self.DL, o, c)
            dr = self.admissible(c + self.DR, o, c)
            if dl and dr:                  # both open: one draw, DL on heads
                heads = self.rng.coin(("fall", tap, step, g), dl_or_dr)
                target = c + (self.DL if heads else self.DR)
            elif dl:
                target = c + self.DL
            elif dr:
                target = c + self.DR
            else:
                return steps
            self.move_grain(g, target, "fall")
            steps += 1

    # -- Initial packings: R5, R8, and a map -------------------------------

    def ground(self):
        """R5: every site full, even rows A, odd rows B.  Draws nothing."""
        for y, row in enumerate(self.rows):
            for c in row:
                self.cell[c] = A if y % 2 == 0 else B
        self.renumber()

    def top_row_open(self):
        """R8's stopping test: is some (s, o) of row H-1 admissible(s, o, no grain)?"""
        return any(self.admissible(s, o, NO_GRAIN) for s in self.rows[-1] for o in (A, B))

    def rain(self, max_grains, rain_stop="full"):
        """R8: drops into the top row; grains are numbered in placement order.
        rain_stop = first_reject ends the rain at the first rejected drop."""
        top = self.rows[-1]
        open_pair = self.top_row_open()
        drop = 0
        while True:
            if len(self.site_of) == max_grains:        # both stopping tests come
                return                                  # before the drop's draws
            if not open_pair:
                return
            n = len(self.site_of)
            k = self.rng.index(len(top), ("rain-site", 0, drop, n),
                               lambda k: f"k={k} x={self.xy(top[k])[0]}")
            o = A if self.rng.coin(("rain-orientation", 0, drop, n), a_or_b) else B
            s = top[k]
            if self.admissible(s, o, NO_GRAIN):
                g = self.place(s, o)
                self.event("place", g)
                self.fall(g, 0, drop)
                # Only an accepted drop changes the box, so only then can
                # the stopping test change.
                open_pair = self.top_row_open()
            elif rain_stop == "first_reject":
                return             # after the rejected drop's two draws
            drop += 1              # (a rejected drop spends its two draws)

    # -- R9 Obstacles -------------------------------------------------------

    def obstacle(self, c, o, d):
        """R9: c_d(g) for the grain at c with orientation o; d is DL or DR."""
        if c < self.row1:                          # 1. y = 0: FLOOR
            return FLOOR
        t = c + d                                  # T, in row y-1
        v = self.cell[t]
        if v == OUTSIDE:                           # 2. x = -1 or 2L-1: a wall
            return WALL_LEFT if d == self.DL else WALL_RIGHT
        if v != EMPTY:                             # 3. the grain on T
            return t
        # T is an empty site, so admissible(T, o, g) fails exactly when an
        # o-grain other than g stands at an o-axis neighbour of T: 5. that
        # grain, the lower one if both; 4. else NONE.
        lower, upper = self.axis[o]
        if self.cell[t + lower] == o:              # (the lower one is never g)
            return t + lower
        if self.cell[t + upper] == o and t + upper != c:
            return t + upper
        return NONE

    # -- R10 Loads ----------------------------------------------------------

    def compute_loads(self):
        """R10: the loads of the configuration as it stands.

        Returns (load, frozen): load[c] for the grain at cell c, and the totals
        load[FLOOR], load[WALL_LEFT], load[WALL_RIGHT], load[UNSUPPORTED];
        frozen[c] for the grain at c.
        """
        cell = self.cell
        load = [1.0] * len(cell) + [0.0] * 4      # every load 1.0; F, WL, WR, U +0.0
        frozen = [False] * len(cell)
        for row in reversed(self.rows):          # rows from y = H-1 down to 0;
            for c in row:                        # first the A grains, ascending x,
                if cell[c] == A:
                    self.hand_on(c, A, load, frozen)
            for c in reversed(row):              # then the B grains, descending x
                if cell[c] == B:
                    self.hand_on(c, B, load, frozen)
        return load, frozen

    def hand_on(self, c, o, load, frozen):
        """R10: evaluate the grain at c: read its load, decide frozen, hand it on."""
        w = load[c]
        is_frozen = w >= self.w_c                # a load equal to w_c is frozen
        frozen[c] = is_frozen
        dl = self.obstacle(c, o, self.DL)
        dr = self.obstacle(c, o, self.DR)
        a, b = (dl, dr) if o == A else (dr, dl)  # a: in the axis direction (R2)
        if effective(a, is_frozen) and effective(b, is_frozen):
            s = self.q * w                       # one rounded multiplication;
            load[a] += s                         # a receives s, then
            load[b] += w - s                     # b receives load - s
        elif effective(a, is_frozen):
            load[a] += w
        elif effective(b, is_frozen):
            load[b] += w
        else:
            load[UNSUPPORTED] += w

    # -- R11 Taps -----------------------------------------------------------

    def is_frozen(self, g):
        """R11(b): is grain g frozen when it is drawn?"""
        if self.w_c == math.inf:                 # R13: nothing is frozen
            return False
        if self.schedule == "move":
            return self.current_frozen[self.site_of[g]]  # the current loads
        return self.start_frozen[g]              # the start-of-tap loads

    def free_neighbours(self, c):
        """R11(c): neighbour positions that are empty sites or outside the box."""
        count = 0
        for d in self.neighbours:
            v = self.cell[c + d]
            if v == EMPTY or v == OUTSIDE:
                count += 1
        return count

    def excite(self, g, u1, u2, u3):
        """R11(c) for a grain that is not frozen; returns whether it changed."""
        site = self.site_of[g]
        vertical = self.stride if u1 < self.p_up else -self.stride   # up, else down
        horizontal = -1 if u2 < 0.5 else +1                          # left, else right
        target = site + vertical + horizontal
        changed = False
        if self.admissible(target, self.cell[site], site):
            self.move_grain(g, target, "move")
            site = target
            changed = True
        free = self.free_neighbours(site)
        if free >= 3 and u3 < 0.5 and self.admissible(site, OTHER[self.cell[site]], site):
            self.turn_grain(g)
            changed = True
        return changed

    def relax(self, tap):
        """R11(d): sweeps in site order until a sweep moves no grain."""
        sweep = 0
        while True:
            moved = False
            for c in self.sites:
                g = self.grain_at[c]
                if g != NO_GRAIN and self.fall(g, tap, sweep) > 0:
                    moved = True
                    self.changed[g] = True       # R12: a fall counts for mu
            if self.log:
                self.log.write("E sweep\n")
            sweep += 1
            if not moved:
                break

    def tap(self, t, start_loads):
        """R11: tap t; start_loads are the loads of the relaxed configuration.
        Returns mu(t) (R12)."""
        self.renumber()  # R11(a): number the grains in site order
        n = len(self.site_of)
        counted = [c < self.region_end for c in self.site_of]   # R12: in the bottom region
        self.changed = [False] * n
        if start_loads is not None:              # R11(b): frozen by grain number
            frozen_at_cell = start_loads[1]
            self.start_frozen = [frozen_at_cell[c] for c in self.site_of]
            self.current_frozen = frozen_at_cell
        rng = self.rng
        up_or_down = lambda u: "up" if u < self.p_up else "down"
        for step in range(n):                    # R11(c): N steps, none if N = 0
            # I(N) picks among all N grains, frozen or not.
            i = rng.index(n, ("pick", t, step, -1), grain_k)
            frozen = self.is_frozen(i)
            u1 = rng.uniform(("u1", t, step, i), unused if frozen else up_or_down)
            u2 = rng.uniform(("u2", t, step, i), unused if frozen else left_or_right)
            u3 = rng.uniform(("u3", t, step, i), unused if frozen else turn_or_not)
            if frozen:
                continue
            if self.excite(i, u1, u2, u3):
                self.changed[i] = True
                if self.schedule == "move" and self.w_c != math.inf:
                    self.current_frozen = self.compute_loads()[1]
        self.relax(t)                            # R11(d)
        region = sum(counted)
        moved = sum(1 for g in range(n) if counted[g] and self.changed[g])
        return moved / region if region else 0.0

    # -- R12 Observables ----------------------------------------------------

    def observe(self, loads, mu):
        """R12: the observables of the relaxed configuration, given its loads."""
        n = len(self.site_of)
        if n == 0:
            return {"rho": 0.0, "mu": 0.0, "R": 0.0, "phi": 0.0, "N": 0}
        in_region = sum(1 for c in self.region_sites if self.cell[c] != EMPTY)
        values = {"rho": in_region / len(self.region_sites), "mu": mu, "N": n}
        if loads is not None:
            load, frozen = loads
            values["R"] = (load[WALL_LEFT] + load[WALL_RIGHT]) / n
            values["phi"] = sum(1 for c in self.site_of if frozen[c]) / n
        return values


def effective(obstacle, frozen):
    """R10: a grain or the floor is effective; a wall only under a frozen grain."""
    if obstacle == NONE:
        return False
    if obstacle == WALL_LEFT or obstacle == WALL_RIGHT:
        return frozen                            # friction holds a frozen grain
    return True


# ---------------------------------------------------------------------------
# Map files (FORMATS.md section 2).


def read_map(path):
    """Returns a Model holding the map's grains, numbered in site order."""
    lines = read_lines(path, 67108864)

    def line(k):
        return lines[k - 1] if k <= len(lines) else None

    if line(1) != "frictris-map 1":
        refuse(f"{path}:1:1", "not a frictris map (the first line must be 'frictris-map 1')")
    sizes = []
    for k, name, low in ((2, "width", 2), (3, "height", 1)):
        text = line(k)
        if text is None or not text.startswith(name + " "):
            refuse(f"{path}:{k}:1", f"expected '{name} N'")
        sizes.append(parse_integer(f"{path}:{k}:{len(name) + 2}", text[len(name) + 1:], low, MAX_SIDE))
    L, H = sizes
    if math.ceil(H / 2) * L + (H // 2) * (L - 1) > MAX_SITES:
        refuse(f"{path}:3:8", f"a box of {L} x {H} has more than {MAX_SITES} sites (R1)")
    model = Model(L, H)
    if len(lines) < 3 + H:
        refuse(f"{path}:{len(lines) + 1}:1", f"the map has {len(lines) - 3} rows, the height is {H}")
    if len(lines) > 3 + H:
        refuse(f"{path}:{4 + H}:1", "text after the last row")
    for k in range(H):
        y, text = H - 1 - k, lines[3 + k]
        where = lambda x: f"{path}:{4 + k}:{x + 1}"
        for x in range(max(len(text), 2 * L - 1)):
            ch = text[x] if x < len(text) else None
            if x > 2 * L - 2 or (x + y) % 2:            # not a site: a space
                if ch not in (" ", None):
                    refuse(where(x), f"{ch!r} where no site is (expected a space)")
            elif ch is None:
                refuse(where(x), "the row ends before this site")
            elif ch in "/\\.":
                model.cell[model.at(x, y)] = {"/": A, "\\": B, ".": EMPTY}[ch]
            else:
                refuse(where(x), f"{ch!r}: a site must be '/', '\\' or '.'")
    for c in model.sites:                                # R3, at the lower grain
        o = model.cell[c]
        if o != EMPTY and model.cell[c - model.axis[o][0]] == o:
            x, y = model.xy(c)
            refuse(f"{path}:{H - y + 3}:{x + 1}", "two grains of one orientation touch along their axis (R3)")
    model.renumber()
    return model


def map_text(model):
    out = ["frictris-map 1", f"width {model.L}", f"height {model.H}"]
    for y in reversed(range(model.H)):
        chars = [" "] * (2 * model.L - 1)
        for c in model.rows[y]:
            chars[model.xy(c)[0]] = {A: "/", B: "\\", EMPTY: "."}[model.cell[c]]
        out.append("".join(chars).rstrip(" "))
    return "\n".join(out) + "\n"


# ---------------------------------------------------------------------------
# Scene files (FORMATS.md section 1).

DEFAULTS = {"width": 40, "height": 40, "w_c": 12.0, "p_up": 0.5, "q": 0.5, "seed": 1,
            "taps": 1000, "init": "rain", "max_grains": None, "schedule": "tap",
            "record": ["rho", "mu", "R", "phi", "N"], "engine": "ref", "precision": "double",
            "rain_stop": "full"}
OBSERVABLES = ["rho", "mu", "R", "phi", "N"]


def unquote(where, text):
    """A quoted map path (FORMATS.md section 0): returns (path, what follows)."""
    path, k = [], 1
    while k < len(text):
        ch = text[k]
        if ch == '"':
            return "".join(path), text[k + 1:]
        if ch == "\\":
            nxt = text[k + 1:k + 2]
            if nxt in ('"', "\\"):
                path.append(nxt)
                k += 2
                continue
            if nxt == "x" and re.match(r"[0-9a-fA-F]{2}\Z", text[k + 2:k + 4]) and text[k + 2:k + 4] != "00":
                path.append(chr(int(text[k + 2:k + 4], 16)))
                k += 4
                continue
            refuse(where, "a backslash must start \\\\, \\\" or \\xNN")
        path.append(ch)
        k += 1
    refuse(where, "the quoted path has no closing '\"'")


def value_of(key, value, where, folder):
    if key in ("width", "height"):
        return parse_integer(where, value, 2 if key == "width" else 1, MAX_SIDE)
    if key == "w_c":
        return parse_real(where, value, 0, math.inf, allow_inf=True)
    if key in ("p_up", "q"):
        return parse_real(where, value, 0, 1)
    if key == "seed":                     # R6: 0 is refused
        return parse_integer(where, value, 1, 4294967295)
    if key == "taps":
        return parse_integer(where, value, 0, 10 ** 12)
    if key == "max_grains":
        return None if value == "none" else parse_integer(where, value, 0, MAX_SITES)
    if key == "init":
        if value in ("rain", "ground"):
            return value
        if value.startswith("map:") and len(value) > 4:
            path = value[4:]              # relative to the scene file's folder
            return ("map", os.path.join(folder, path))
        refuse(where, f"init = {value}: must be rain, ground or map:PATH")
    if key == "schedule":
        if value not in ("tap", "move"):
            refuse(where, f"schedule = {value}: must be tap or move")
        return value
    if key == "record":
        if value == "none":
            return []
        names = [name.strip(" ") for name in value.split(",")]
        for name in names:
            if name not in OBSERVABLES or names.count(name) > 1:
                refuse(where, f"record = {value}: a subset of rho, mu, R, phi, N, each once")
        return [name for name in OBSERVABLES if name in names]
    if key == "engine":                   # R14: selects frictris's engine only
        if value not in ("ref", "fast"):
            refuse(where, f"engine = {value}: must be ref or fast")
        return value
    if key == "rain_stop":                # R8: when the rain ends
        if value not in ("full", "first_reject"):
            refuse(where, f"rain_stop = {value}: must be full or first_reject")
        return value
    if key == "precision":                # R15 is not part of this example
        if value != "double":
            refuse(where, f"precision = {value}: only double is implemented here")
        return value


def read_scene(path):
    scene, where_of = dict(DEFAULTS), {}
    folder = os.path.dirname(path)
    for number, line in enumerate(read_lines(path, 16 * 1048576), 1):
        if len(line) > 8192:
            refuse(f"{path}:{number}:8193", "a line is at most 8192 bytes")
        if line.strip(" ") == "" or line.lstrip(" ").startswith("#"):
            continue
        if "=" not in line:
            refuse(f"{path}:{number}:1", "expected 'key = value'")
        key, _, rest = line.partition("=")
        key = key.strip(" ")
        column = len(line) - len(rest.lstrip(" ")) + 1
        where = f"{path}:{number}:{column}"
        value = rest.lstrip(" ")
        if key == "init" and value.startswith('map:"'):
            path_text, after = unquote(where, value[4:])
            comment = after.startswith(" ") and after.lstrip(" ").startswith("#")
            if path_text == "" or not (after.strip(" ") == "" or comment):
                refuse(where, "the quoted path is empty, or followed by something")
            value = "map:" + path_text
        else:
            comment = rest.find(" #")           # a '#' after a space
            value = (rest[:comment] if comment >= 0 else rest).strip(" ")
        if key not in DEFAULTS:
            refuse(f"{path}:{number}:1", f"unknown key '{key}'")
        if key in where_of:
            refuse(f"{path}:{number}:1", f"the key {key} is given twice")
        if value == "":
            refuse(where, f"{key}: no value")
        scene[key] = value_of(key, value, where, folder)
        where_of[key] = where
    L, H = scene["width"], scene["height"]
    if isinstance(scene["init"], tuple):  # the map defines the box
        model = read_map(scene["init"][1])
        for key, size in (("width", model.L), ("height", model.H)):
            if key in where_of and scene[key] != size:
                refuse(where_of[key], f"{key} = {scene[key]} disagrees with the map's {size}")
        scene["map"] = model
    elif math.ceil(H / 2) * L + (H // 2) * (L - 1) > MAX_SITES:
        last = [where_of[key] for key in where_of if key in ("width", "height")]
        refuse(last[-1] if last else path, f"a box of {L} x {H} has more than {MAX_SITES} sites (R1)")
    return scene


# ---------------------------------------------------------------------------
# A run (MODEL.md "Initial packing and run") and the trace (FORMATS.md 3).


def run(scene, draws_file):
    if "map" in scene:
        model = scene["map"]
        model.w_c, model.q, model.p_up, model.schedule = scene["w_c"], scene["q"], scene["p_up"], scene["schedule"]
    else:
        model = Model(scene["width"], scene["height"], scene["w_c"], scene["q"], scene["p_up"], scene["schedule"])
    model.log = draws_file
    model.rng = Stream(scene["seed"], draws_file)
    if draws_file:
        draws_file.write("# frictris draw log (tests/conform/python/frictris.py), FORMATS.md section 7\n")
    if scene["init"] == "rain":
        model.rain(scene["max_grains"], scene["rain_stop"])  # R8
    elif scene["init"] == "ground":
        model.ground()                                   # R5
    else:
        model.changed = [False] * len(model.site_of)     # the map, relaxed (tap 0)
        model.relax(0)
    # The loads are needed for the frozen flags (unless w_c = inf, R13) and
    # for R and phi.
    need_loads = scene["w_c"] != math.inf or "R" in scene["record"] or "phi" in scene["record"]
    loads = model.compute_loads() if need_loads else None
    columns = ["t"] + scene["record"]
    trace = [",".join(columns)]

    def observe(t, mu):
        values = model.observe(loads, mu)
        fields = [str(t)]
        for name in scene["record"]:
            fields.append(str(values[name]) if name == "N" else format_g17(values[name]))
        trace.append(",".join(fields))

    observe(0, 0.0)
    for t in range(1, scene["taps"] + 1):
        mu = model.tap(t, loads)
        loads = model.compute_loads() if need_loads else None
        observe(t, mu)
    return "\n".join(trace) + "\n", map_text(model)


def loads_text(model):
    """The loads dump (FORMATS.md section 4) of the model as it stands."""
    load, frozen = model.compute_loads()
    out = [f"N {len(model.site_of)}"]
    for name, slot in (("F", FLOOR), ("WL", WALL_LEFT), ("WR", WALL_RIGHT), ("U", UNSUPPORTED)):
        out.append(f"{name} {format_a(load[slot])}")
    for c in model.sites:
        if model.cell[c] != EMPTY:
            x, y = model.xy(c)
            out.append(f"{x} {y} {LETTER[model.cell[c]]} {format_a(load[c])}")
    return "\n".join(out) + "\n"


def write(path, text):
    try:
        with open(path, "w", newline="\n") as f:
            f.write(text)
    except OSError as e:
        refuse(path, f"cannot write: {e.strerror}")


def main(argv):
    parser = argparse.ArgumentParser(prog="frictris.py", description=__doc__.split("\n")[0])
    commands = parser.add_subparsers(dest="command", required=True)
    p = commands.add_parser("run", help="run a scene")
    p.add_argument("scene")
    p.add_argument("--trace", required=True)
    p.add_argument("--map", required=True)
    p.add_argument("--draws")
    p = commands.add_parser("loads", help="the R10 loads of a map as it stands")
    p.add_argument("map")
    p.add_argument("w_c")
    p.add_argument("q")
    p.add_argument("out")
    args = parser.parse_args(argv)
    try:
        if args.command == "run":
            scene = read_scene(args.scene)
            draws = None
            if args.draws:
                try:
                    draws = open(args.draws, "w", newline="\n")
                except OSError as e:
                    refuse(args.draws, f"cannot write: {e.strerror}")
            try:
                trace, final_map = run(scene, draws)
            finally:
                if draws:
                    draws.close()
            write(args.trace, trace)
            write(args.map, final_map)
        else:
            model = read_map(args.map)
            model.w_c = parse_real("W_C", args.w_c, 0, math.inf, allow_inf=True)
            model.q = parse_real("Q", args.q, 0, 1)
            write(args.out, loads_text(model))
    except BadInput as e:
        print(f"frictris.py: {e}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
