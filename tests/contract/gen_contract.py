#!/usr/bin/python3
"""gen_contract.py - the argument-contract test's cases, generated from the
installed headers (tests/contract/README in test_contract.c's comment).

    gen_contract.py OUT.c TEST.c HEADER_DIR...

Lists every function the headers export (FT_EXPORT declarations in
HEADER_DIR/*.h) and writes OUT.c: for each pointer argument that may not be
NULL, one case calling the function with NULL there and fixtures elsewhere
(FX_... macros of TEST.c), which must give FT_ERR_ARG (a function returning
an ft_error), the documented result for NULL (NULL_RESULT in TEST.c; 0, a
null pointer or a zeroed struct otherwise), or, for a void function,
return without crashing.  TEST.c states which arguments may be NULL
(NULL_OK(fn, arg...); a diag and a ctx always may) and holds the hand-written
cases, CASE(fn, ...).  A function with no case at all fails the build.
"""
import os
import re
import sys

ALWAYS_NULL_OK = {"diag", "ctx", "hook_ctx", "observer_ctx", "load_ctx"}


def strip_comments(text):
    return re.sub(r"/\*.*?\*/", " ", text, flags=re.S)


def split_params(plist):
    out, depth, cur = [], 0, ""
    for ch in plist:
        if ch == "(":
            depth += 1
        elif ch == ")":
            depth -= 1
        if ch == "," and depth == 0:
            out.append(cur.strip())
            cur = ""
        else:
            cur += ch
    if cur.strip():
        out.append(cur.strip())
    return out


def parse_param(p):
    """(type, name, base, stars) of one parameter."""
    m = re.match(r"^(.*?)(\w+)\s*(\[\s*\w*\s*\])?$", p)
    typ, name, arr = m.group(1).strip(), m.group(2), m.group(3)
    stars = typ.count("*") + (1 if arr else 0)
    base = re.sub(r"\bconst\b|\*", " ", typ).split()
    return typ + (" *" if arr else ""), name, "_".join(base), stars


def parse_headers(dirs):
    """The exported functions, in header order, and the function-pointer
    typedefs."""
    funcs, fnptrs = [], set()
    for d in dirs:
        for h in sorted(os.listdir(d)):
            if not h.endswith(".h"):
                continue
            text = strip_comments(open(os.path.join(d, h)).read())
            text = re.sub(r"^\s*#.*$", " ", text, flags=re.M)
            for m in re.finditer(r"typedef[^;()]*\(\s*\*\s*(\w+)\s*\)", text):
                fnptrs.add(m.group(1))
            for m in re.finditer(r"FT_EXPORT\s+([^;{]*?)\b(ft_\w+)\s*\(([^;{]*?)\)\s*(FT_PRINTF\([^)]*\))?\s*;", text, flags=re.S):
                ret = " ".join(m.group(1).split())
                params = [] if m.group(3).strip() in ("void", "") else split_params(" ".join(m.group(3).split()))
                funcs.append({"header": h, "ret": ret, "name": m.group(2),
                              "params": [p for p in params if p != "..."],
                              "variadic": "..." in params})
    return funcs, fnptrs


def test_tables(test_text):
    null_ok, null_result, hand = {}, {}, {}
    body = strip_comments(test_text)
    for m in re.finditer(r"^NULL_OK\((\w+)((?:,\s*\w+)*)\)", body, flags=re.M):
        null_ok.setdefault(m.group(1), set()).update(a.strip() for a in m.group(2).split(",") if a.strip())
    for m in re.finditer(r"^NULL_RESULT\((\w+),\s*(.*)\)\s*$", body, flags=re.M):
        null_result[m.group(1)] = m.group(2)
    for m in re.finditer(r"\bCASE\w*\(\s*(ft_\w+)", body):
        hand[m.group(1)] = hand.get(m.group(1), 0) + 1
    overrides = set(re.findall(r"#define\s+(FXN_\w+)", body))
    return null_ok, null_result, hand, overrides


def is_pointer(param, fnptrs):
    _, _, base, stars = parse_param(param)
    return stars > 0 or base in fnptrs


def main(argv):
    out_path, test_path, dirs = argv[1], argv[2], argv[3:]
    funcs, fnptrs = parse_headers(dirs)
    test_text = open(test_path).read()
    null_ok, null_result, hand, overrides = test_tables(test_text)
    overrides_of = dict(re.findall(r"#define\s+(FX\w*)\s+(.*)", strip_comments(test_text)))
    names = {f["name"] for f in funcs}
    unknown = sorted((set(null_ok) | set(null_result) | set(hand)) - names)
    if unknown:
        sys.exit("gen_contract: %s names functions no header exports: %s" % (test_path, " ".join(unknown)))
    cases, lines, uncovered = [], [], []
    for f in funcs:
        n = 0
        allowed = ALWAYS_NULL_OK | null_ok.get(f["name"], set())
        parsed = [parse_param(p) for p in f["params"]]
        frees = re.search(r"_(free|clear)$", f["name"]) is not None
        if any(b == "va_list" for (_, _, b, _) in parsed):
            # no va_list can be made outside a variadic function: the
            # hand-written cases of TEST.c cover these
            if hand.get(f["name"], 0) == 0:
                uncovered.append(f["name"])
            continue
        for k, p in enumerate(f["params"]):
            if not is_pointer(p, fnptrs):
                continue
            pname = parsed[k][1]
            if pname in allowed and not frees:
                continue
            if frees and k > 0:
                continue
            args = []
            for j, (typ, nm, base, stars) in enumerate(parsed):
                if j == k and stars == 0:  # a function pointer
                    args.append("(%s)0" % typ)
                elif j == k:
                    args.append("(%s)FX_NULL" % typ)
                elif "FXN_%s_%s" % (f["name"], nm) in overrides:
                    args.append("FXN_%s_%s" % (f["name"], nm))
                else:
                    args.append("FX_%s%s" % (base, "_p%d" % stars if stars else ""))
            # a variadic (printf-like) call gets one argument after its
            # format, so that no compiler takes a non-literal format with no
            # arguments for a format-security error (clang's -Wformat-security)
            call = "%s(%s)" % (f["name"], ", ".join(args)) if not f["variadic"] else \
                "%s(%s, 0)" % (f["name"], ", ".join(args))
            cid = "gen_%s__%s" % (f["name"], pname)
            lines.append("static void %s(fx *f)\n{\n    (void)f;" % cid)
            ret = f["ret"]
            if ret == "void":
                lines.append("    %s;" % call)
            elif ret == "ft_error":
                lines.append("    EXPECT_ARG(%s);" % call)
                if any(overrides_of.get(a, "").strip() == "FX_OUT" for a in args):
                    lines.append("    EXPECT_PTR(f->handle_out, NULL); /* a new handle's pointer */")
            else:
                expect = null_result.get(f["name"])
                if "*" in ret:
                    lines.append("    EXPECT_PTR(%s, %s);" % (call, expect or "NULL"))
                elif ret == "double":
                    lines.append("    EXPECT_REAL(%s, %s);" % (call, expect or "0.0"))
                elif re.match(r"^(ft_grain|ft_obstacle|ft_manifest_file)$", ret):
                    lines.append("    %s r = %s;\n    %s e = %s;\n    EXPECT_BYTES(&r, &e, sizeof r);"
                                 % (ret, call, ret, expect or "{0}"))
                else:
                    lines.append("    EXPECT_INT(%s, %s);" % (call, expect or "0"))
            lines.append("}\n")
            cases.append('    {"%s", "%s", %s},' % (f["name"], pname, cid))
            n += 1
        if n == 0 and hand.get(f["name"], 0) == 0:
            uncovered.append(f["name"])
    if uncovered:
        sys.exit("gen_contract: no contract case for %d exported function(s): %s\n"
                 "(add CASE(fn, ...) lines to %s)" % (len(uncovered), " ".join(uncovered), test_path))
    with open(out_path + ".tmp", "w") as o:
        o.write("/* Generated by tests/contract/gen_contract.py from the installed headers: do not edit. */\n")
        o.write("\n".join(lines))
        o.write("\nconst gen_case gen_cases[] = {\n%s\n};\n" % "\n".join(cases))
        o.write("const size_t gen_case_count = %d;\n" % len(cases))
        o.write("const size_t hand_case_count = %d;\n" % sum(hand.values()))
        o.write("const char *const exported[] = {\n%s\n};\n" % "\n".join('    "%s",' % f["name"] for f in funcs))
        o.write("const size_t exported_count = %d;\n" % len(funcs))
    os.replace(out_path + ".tmp", out_path)


if __name__ == "__main__":
    main(sys.argv)
