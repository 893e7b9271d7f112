"""C for the Taylor coefficients of a second-order ODE theta'' = F(theta, v; p), by
automatic differentiation in Taylor mode (the recurrences of Moore; Jorba & Zou 2005).

Given the normalised coefficients Y[0], Y[1] of theta at a point and V[0..order-2] of
the input v, the emitted function fills Y[2..order] from Y[k+2] = [F]_k / ((k+1)(k+2)),
where [F]_k, the k-th coefficient of F, is built node by node: sums term by term,
products by Cauchy convolution, sin and cos of a series by their coupled recurrences
k s_k = sum_j j a_j c_(k-j), k c_k = -sum_j j a_j s_(k-j). Subexpressions free of theta
and v are computed once, before the recurrence. Nothing here knows the model.

A second order's series also comes in a lanes version (``name_lanes``), which computes
CRW_LANES runs' coefficients at once, one run per lane of a vector, each lane the scalar
version's sums and products in its order: the same coefficients to the bit, for a batch of
runs advanced together.

Speed: every convolution is ``crw_cauchy`` (four partial sums, so the additions do not
wait on one another), the pair of sin and cos ``crw_sincos_next`` (both sums in one pass,
two lanes wide), and every division by k a product with the table ``crw_taylor_recip`` of
1/k (correctly rounded; at most one ulp from the quotient). The product of an input series
b with a sum A cos(u) + B sin(u) (A and B constants, as the addition formula makes
sin(phi - theta1)) is A (b (x) cos u) + B (b (x) sin u), whose two convolutions
``crw_sincos_next`` makes in the pass of the pair's own recurrence: each pair of u's it
loads serves both.
"""
import re

import sympy as sp

#: Largest order the emitted functions accept (the local arrays' length).
MAX_ORDER = 40

#: Runs whose series a lanes function (second_order_function) computes together: the
#: doubles of one AVX2 register.
LANES = 4


class _Emitter:
    def __init__(self, printer, series):
        self.printer, self.series = printer, series          # series: {symbol: C array}
        self.pre, self.body, self.memo, self.names = [], [], {}, []
        self.pairs = set()                  # arrays of (cos, sin) pairs, twice as long
        # A series a cos u + b sin u of constants a, b: name -> ((cos, sin) pairs of u, a, b)
        self.linear = {}
        self.recurrence = {}                # pairs of u -> (body index, d, s, c) of its pass
        self.product = {}                   # pairs of u -> (input series b, pairs of b (x) u)
        self._argument = {}                 # pairs of u -> the series u

    def _new(self):
        self.names.append(f"n{len(self.names) + 1}")
        return self.names[-1]

    def node(self, e):
        """('series', C array) or ('scalar', C expression) for the sympy node e."""
        if e in self.memo:
            return self.memo[e]
        if e in self.series:
            out = ("series", self.series[e])
        elif not e.free_symbols & set(self.series):
            name = f"c{len(self.pre)}"
            self.pre.append(f"    const double {name} = {self.printer.doprint(e)};")
            out = ("scalar", name)
        elif isinstance(e, sp.Add):
            out = self._add([self.node(a) for a in e.args])
        elif isinstance(e, sp.Mul):
            out = self._mul([self.node(a) for a in e.args])
        elif isinstance(e, (sp.sin, sp.cos)):
            out = self._trig(e)
        else:
            raise NotImplementedError(f"Taylor mode for {type(e).__name__}: {e}")
        self.memo[e] = out
        return out

    def _add(self, parts):
        name = self._new()
        terms = [f"{a}[k]" for kind, a in parts if kind == "series"]
        const = [a for kind, a in parts if kind == "scalar"]
        rhs = " + ".join(terms) + (f" + (k == 0 ? {' + '.join(const)} : 0.0)" if const else "")
        self.body.append(f"        {name}[k] = {rhs};")
        return ("series", name)

    def _mul(self, parts):
        const = [a for kind, a in parts if kind == "scalar"]
        series = [a for kind, a in parts if kind == "series"]
        fused = self._fused(series)
        if fused:
            series = [fused]
        acc = series[0]
        for b in series[1:]:
            name = self._new()
            self.body.append(f"        {name}[k] = crw_cauchy({acc}, {b}, 0, k);")
            acc = name
        if not const:
            return ("series", acc)
        name = self._new()
        self.body.append(f"        {name}[k] = {' * '.join(const)} * {acc}[k];")
        return ("series", name)

    def _fused(self, series):
        """The product of an input series with a series linear in a pair (self.linear), from
        the pair's pass with that input (the first such input of each pair only); None if
        ``series`` is not two such factors."""
        if len(series) != 2:
            return None
        inputs = set(self.series.values())
        for b, u in (series, series[::-1]):
            if b not in inputs or u not in self.linear:
                continue
            cs, a_cos, a_sin = self.linear[u]
            if cs not in self.product:
                at, d, s, c = self.recurrence[cs]
                prod = self._new()
                self.pairs.add(prod)
                self.body[at:at + 6] = [
                    "        if (k == 0) {",
                    f"            {s}[0] = {cs}[1] = sin({self._argument[cs]}[0]);",
                    f"            {c}[0] = {cs}[0] = cos({self._argument[cs]}[0]);",
                    f"            {prod}[0] = {b}[0] * {cs}[0];",
                    f"            {prod}[1] = {b}[0] * {cs}[1];",
                    "        } else {",
                    f"            crw_sincos_next({d}, {cs}, {s}, {c}, {b}, {prod}, k);",
                    "        }"]
                self.product[cs] = (b, prod)
                # the lines after the pass moved by two
                self.recurrence = {key: (i + 2 if i > at else i, *rest)
                                   for key, (i, *rest) in self.recurrence.items()}
            b_in, prod = self.product[cs]
            if b_in != b:
                continue
            name = self._new()
            terms = [f"{self.printer.doprint(a)} * {prod}[2 * k{lane}]"
                     for a, lane in ((a_cos, ""), (a_sin, " + 1")) if a != 0]
            rhs = terms[0]
            for t in terms[1:]:
                rhs += f" - {t[1:]}" if t.startswith("-") else f" + {t}"
            self.body.append(f"        {name}[k] = {rhs};")
            return name
        return None

    def _linear(self, out, cs, terms):
        """Record ``out`` = sum of coef * series over ``terms`` as linear in the pair ``cs``
        if every series is."""
        reps = [self.linear.get(x) for _, x in terms]
        if all(r is not None and r[0] == cs for r in reps):
            self.linear[out] = (cs, sp.expand(sum(k * r[1] for (k, _), r in zip(terms, reps))),
                                sp.expand(sum(k * r[2] for (k, _), r in zip(terms, reps))))

    def _trig(self, e):
        """sin or cos of a series. Of a constant plus a series, by the addition formula;
        of minus a series, by parity: both reuse the recurrence of the inner series."""
        arg = e.args[0]
        s, c = self._pair(arg)
        return ("series", s if isinstance(e, sp.sin) else c)

    def _pair(self, arg):
        """(sin, cos) series of the series ``arg``."""
        key = ("trig", arg)
        if key in self.memo:
            return self.memo[key]
        const = [a for a in sp.Add.make_args(arg) if not a.free_symbols & set(self.series)]
        if isinstance(arg, sp.Add) and const:
            c0 = sp.Add(*const)
            s_in, c_in = self._pair(arg - c0)
            sc, cc = self.node(sp.sin(c0))[1], self.node(sp.cos(c0))[1]
            s, c = self._new(), self._new()
            self.body += [f"        {s}[k] = {sc} * {c_in}[k] + {cc} * {s_in}[k];",
                          f"        {c}[k] = {cc} * {c_in}[k] - {sc} * {s_in}[k];"]
            base = self.linear.get(c_in, (None,))[0]
            S_c, C_c = sp.Symbol(sc), sp.Symbol(cc)
            self._linear(s, base, [(S_c, c_in), (C_c, s_in)])
            self._linear(c, base, [(C_c, c_in), (-S_c, s_in)])
        elif isinstance(arg, sp.Mul) and arg.args[0] == -1:
            s_in, c_in = self._pair(-arg)
            s = self._new()
            self.body.append(f"        {s}[k] = -{s_in}[k];")
            self._linear(s, self.linear.get(s_in, (None,))[0], [(-1, s_in)])
            c = c_in
        else:
            _, a = self.node(arg)
            d, s, c = self._new(), self._new(), self._new()     # d: j a_j, then sin, cos
            cs = self._new()                                    # (cos, sin) side by side
            self.pairs.add(cs)
            self.recurrence[cs] = (len(self.body) + 1, d, s, c)
            self._argument[cs] = a
            self.linear[s], self.linear[c] = (cs, 0, 1), (cs, 1, 0)
            self.body += [
                f"        {d}[k] = k * {a}[k];",
                "        if (k == 0) {",
                f"            {s}[0] = {cs}[1] = sin({a}[0]);",
                f"            {c}[0] = {cs}[0] = cos({a}[0]);",
                "        } else {",
                f"            crw_sincos_next({d}, {cs}, {s}, {c}, NULL, NULL, k);",
                "        }"]
        self.memo[key] = (s, c)
        return s, c


def support():
    """(declaration, definition) of what the emitted functions use: the table of 1/k
    (public: the integrator's own recurrences use it) and the convolution."""
    recip = ", ".join(["0.0"] + [repr(1.0 / k) for k in range(1, MAX_ORDER + 3)])
    decl = (f"/* 1/k for k = 1..{MAX_ORDER + 2}, correctly rounded ([0] = 0). */\n"
            f"extern const double crw_taylor_recip[{MAX_ORDER + 3}];")
    definition = f"""const double crw_taylor_recip[{MAX_ORDER + 3}] = {{{recip}}};

/* The Cauchy product's k-th term, sum over j = lo..k of a[j] b[k - j]: the inner
 * terms in four partial sums, then the two outer ones, which hold the newest
 * coefficients (a[k], b[k - lo]), so that little waits on them. */
static inline double crw_cauchy(const double *a, const double *b, int lo, int k)
{{
    if (k == lo) return a[lo] * b[0];
    double s0 = 0.0, s1 = 0.0, s2 = 0.0, s3 = 0.0;
    int j = lo + 1;
    for (; j + 3 < k; j += 4) {{
        s0 += a[j] * b[k - j];
        s1 += a[j + 1] * b[k - j - 1];
        s2 += a[j + 2] * b[k - j - 2];
        s3 += a[j + 3] * b[k - j - 3];
    }}
    for (; j < k; j++) s0 += a[j] * b[k - j];
    return ((s0 + s1) + (s2 + s3) + a[k] * b[0]) + a[lo] * b[k - lo];
}}

/* The series' recurrences in two versions where GCC dispatches at load time (glibc's ifunc,
 * on x86-64; __GLIBC__ is defined by <math.h> above, and a C library without ifunc, musl's,
 * gets the one version): one for AVX2 and the baseline one, chosen by the processor. AVX2
 * brings no fused multiply-add (that is FMA's flag), so both round every sum and product
 * alike: the same coefficients to the bit, W about 5% faster (benchmarks/bench_kernel.py). */
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && defined(__GLIBC__)
#define CRW_SERIES_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define CRW_SERIES_CLONES
#endif

/* Two doubles side by side, each lane r + a q[i] rounded as the scalar expression is: GCC's
 * and Clang's vector extension (two lanes of SSE2 or NEON), else a struct of two. */
#if defined(__GNUC__)
typedef double crw_pair __attribute__((vector_size(16)));
#define CRW_LANE(v, i) ((v)[i])
static inline crw_pair crw_pair_axpy(crw_pair r, double a, const double *q)
{{
    crw_pair v;
    memcpy(&v, q, sizeof v);
    return r + a * v;
}}
static inline crw_pair crw_pair_add(crw_pair x, crw_pair y) {{ return x + y; }}
#else
typedef struct {{ double lane[2]; }} crw_pair;
#define CRW_LANE(v, i) ((v).lane[i])
static inline crw_pair crw_pair_axpy(crw_pair r, double a, const double *q)
{{
    r.lane[0] = r.lane[0] + a * q[0];
    r.lane[1] = r.lane[1] + a * q[1];
    return r;
}}
static inline crw_pair crw_pair_add(crw_pair x, crw_pair y)
{{
    x.lane[0] = x.lane[0] + y.lane[0];
    x.lane[1] = x.lane[1] + y.lane[1];
    return x;
}}
#endif

/* The k-th pair from its two sums r = (sum d_j c_(k-j), sum d_j s_(k-j)): s_k = r_0 / k,
 * c_k = -r_1 / k, into s, c and, side by side, cs. The pair is stored as one, so that the
 * next order's load of it (two lanes at once) is forwarded from that store instead of
 * waiting for two halves to reach the cache. */
static inline void crw_sincos_store(crw_pair r, double *cs, double *s, double *c, int k)
{{
    s[k] = CRW_LANE(r, 0) * crw_taylor_recip[k];
    c[k] = -CRW_LANE(r, 1) * crw_taylor_recip[k];
    crw_pair pair;
    CRW_LANE(pair, 0) = c[k];
    CRW_LANE(pair, 1) = s[k];
    memcpy(cs + 2 * k, &pair, sizeof pair);
}}

/* sin and cos of a series together, by their coupled recurrences: s_k = (1/k) sum_j d_j
 * c_(k-j) and c_k = -(1/k) sum_j d_j s_(k-j) over j = 1..k (d_j = j a_j). cs holds the pairs
 * (c_i, s_i) side by side: both sums run as one, two lanes wide, in two partial sums, each
 * d_j loaded once. Where b is not NULL, the same pass makes the k-th pair of the products of
 * the series b with cos and sin, P_k = sum over j = 0..k of b_j (c_(k-j), s_(k-j)), laid
 * out as cs: each pair loaded serves both. */
static inline void crw_sincos_next(const double *d, double *cs, double *s, double *c,
                                   const double *b, double *P, int k)
{{
    crw_pair r0, r1, w0, w1;
    memset(&r0, 0, sizeof r0);
    r1 = w0 = w1 = r0;
    int j = 1;
    for (; j < k; j += 2) {{
        const double *q = cs + 2 * (k - j);
        r0 = crw_pair_axpy(r0, d[j], q);
        r1 = crw_pair_axpy(r1, d[j + 1], q - 2);
        if (b) {{
            w0 = crw_pair_axpy(w0, b[j], q);
            w1 = crw_pair_axpy(w1, b[j + 1], q - 2);
        }}
    }}
    if (j == k) {{
        r0 = crw_pair_axpy(r0, d[k], cs);
        if (b) w0 = crw_pair_axpy(w0, b[k], cs);
    }}
    crw_sincos_store(crw_pair_add(r0, r1), cs, s, c, k);
    if (b) {{
        w0 = crw_pair_axpy(crw_pair_add(w0, w1), b[0], cs + 2 * k);
        memcpy(P + 2 * k, &w0, sizeof w0);
    }}
}}

/* CRW_LANES doubles side by side, one per run, for the lanes functions: GCC's and Clang's
 * vector extension (one AVX2 register; two SSE2 ones in the baseline version), whose every
 * lane rounds each sum and product as the scalar expression does. Passed by pointer only:
 * by value it would change the calling convention between the two versions. Other
 * compilers, or CRW_LANES_SCALAR defined (a test builds it so), make each lanes function a
 * loop of its scalar one over the runs. */
#if defined(__GNUC__) && !defined(CRW_LANES_SCALAR)
#define CRW_LANES_VECTOR
typedef double crw_lanes __attribute__((vector_size(8 * CRW_LANES)));

/* crw_sincos_next in every lane: the same sums in the same order, lane by lane, the pair's
 * two halves (cos, sin) each a vector of the lanes. */
static inline void crw_lanes_sincos_next(const crw_lanes *d, crw_lanes *cs, crw_lanes *s,
                                         crw_lanes *c, const crw_lanes *b, crw_lanes *P,
                                         int k)
{{
    crw_lanes r0c, r0s, r1c, r1s, w0c, w0s, w1c, w1s;
    memset(&r0c, 0, sizeof r0c);
    r0s = r1c = r1s = w0c = w0s = w1c = w1s = r0c;
    int j = 1;
    for (; j < k; j += 2) {{
        const crw_lanes *q = cs + 2 * (k - j);
        r0c = r0c + d[j] * q[0];
        r0s = r0s + d[j] * q[1];
        r1c = r1c + d[j + 1] * q[-2];
        r1s = r1s + d[j + 1] * q[-1];
        if (b) {{
            w0c = w0c + b[j] * q[0];
            w0s = w0s + b[j] * q[1];
            w1c = w1c + b[j + 1] * q[-2];
            w1s = w1s + b[j + 1] * q[-1];
        }}
    }}
    if (j == k) {{
        r0c = r0c + d[k] * cs[0];
        r0s = r0s + d[k] * cs[1];
        if (b) {{
            w0c = w0c + b[k] * cs[0];
            w0s = w0s + b[k] * cs[1];
        }}
    }}
    s[k] = (r0c + r1c) * crw_taylor_recip[k];
    c[k] = -(r0s + r1s) * crw_taylor_recip[k];
    cs[2 * k] = c[k];
    cs[2 * k + 1] = s[k];
    if (b) {{
        P[2 * k] = (w0c + w1c) + b[0] * cs[2 * k];
        P[2 * k + 1] = (w0s + w1s) + b[0] * cs[2 * k + 1];
    }}
}}
#endif"""
    return decl, definition


def _mentions(text, name):
    return re.search(rf"\b{name}\b", text) is not None


def _without_dead(body, root):
    """``body`` without the one-line assignments to arrays nothing reads."""
    body = list(body)
    while True:
        def read(name, lines=body):
            return name == root or any(_mentions(line.split("=", 1)[-1], name) for line in lines
                                       if not line.strip().startswith(f"{name}[k] ="))
        dead = [line for line in body if line.strip().endswith(";")
                and line.strip().split("[")[0].startswith("n")
                and line.strip().split("[")[1].startswith("k] =")
                and not read(line.strip().split("[")[0])]
        if not dead:
            return body
        body = [line for line in body if line not in dead]


def declared(em, arrays):
    """The C declarations of the arrays ``arrays`` of the emitter ``em``: MAX_ORDER + 1
    coefficients each, twice as many for the (cos, sin) pairs."""
    return ", ".join(f"{a}[{(2 if a in em.pairs else 1) * (MAX_ORDER + 1)}]" for a in arrays)


def constants_function(name, em, unpack):
    """(prototype with its comment and count, definition, read-back lines) of
    ``void name_constants(const double *p, double *C)``: the emitted recurrence's
    subexpressions free of the series (``em.pre``), which a run computes once and every
    series reads back from C; and those read-back lines, for the recurrence's body."""
    count = f"{name.upper()}_NC"
    pairs = [line.strip().removeprefix("const double ").rstrip(";").split(" = ", 1)
             for line in em.pre]
    used = {s for _, e in pairs for s in re.findall(r"\b\w+\b", e)}
    unpack = [line for line in unpack if line.split()[2] in used]
    proto = (f"/* The constants of {name}, C[0..{count} - 1], from p: a run computes them "
             "once,\n * every series reads them. */\n"
             f"#define {count} {len(pairs)}\n"
             f"void {name}_constants(const double *p, double *C);")
    body = unpack + [f"    C[{i}] = {e};" for i, (_, e) in enumerate(pairs)]
    definition = (f"void {name}_constants(const double *p, double *C)\n{{\n"
                  + "\n".join(body) + "\n}")
    reads = [f"    const double {c} = C[{i}];" for i, (c, _) in enumerate(pairs)]
    return proto, definition, reads


def second_order_function(name, doc, F, theta, v, printer, unpack_params):
    """(prototypes with their comments, definitions) of
    ``void name(const double *V, int order, const double *C, double *Y)``, of its
    constants' function (constants_function) and of its lanes version (_lanes_function)."""
    em = _Emitter(printer, {theta: "Y", v: "V"})
    kind, root = em.node(sp.sympify(F))
    if kind != "series":
        raise ValueError("F does not depend on theta or v")
    body = _without_dead(em.body, root)
    arrays = [a for a in em.names if any(_mentions(line, a) for line in body)]
    c_proto, c_def, reads = constants_function(name, em, unpack_params)
    proto = f"void {name}(const double *V, int order, const double *C, double *Y)"
    comment = (f"/* {doc}\n * Y[0], Y[1]: theta and theta-dot at the expansion point (in);"
               f" V[0..order-2]: the\n * Taylor coefficients of v there; C: {name}_constants;"
               f" Y[2..order] (out): those\n * of theta. order <= {MAX_ORDER}.\n */")
    l_proto, l_def = _lanes_function(name, em, arrays, body, root, reads, doc)
    body = reads + [f"    double {declared(em, arrays)};",
                    "    for (int k = 0; k + 2 <= order; k++) {", *body,
                    f"        Y[k + 2] = {root}[k] * crw_taylor_recip[k + 1]"
                    " * crw_taylor_recip[k + 2];",
                    "    }"]
    return (f"{c_proto}\n\n{comment}\n{proto};\n\n{l_proto}",
            f"{c_def}\n\nCRW_SERIES_CLONES\n{proto}\n{{\n" + "\n".join(body) + "\n}\n\n"
            + l_def)


_SIN = re.compile(r"^(\s*)(\w+)\[0\] = (\w+)\[1\] = sin\((\w+)\[0\]\);$")
_COS = re.compile(r"^\s*(\w+)\[0\] = (\w+)\[0\] = cos\((\w+)\[0\]\);$")


def _in_lanes(body):
    """The recurrence's lines (_Emitter.body) over crw_lanes arrays: sums and products as
    written (the vector extension's operators), each pass of a (sin, cos) pair by
    crw_lanes_sincos_next, and its first term lane by lane, sin and cos of one argument
    in one loop (one sincos call, as the scalar version's). Any other call has no lanes
    version here: NotImplementedError."""
    out, i = [], 0
    while i < len(body):
        line = body[i]
        first = _SIN.match(line)
        if first:
            pad, s, cs, a = first.groups()
            second = _COS.match(body[i + 1]) if i + 1 < len(body) else None
            if not second or second.group(2) != cs or second.group(3) != a:
                raise NotImplementedError(f"no lanes version of: {line.strip()}")
            c = second.group(1)
            out += [f"{pad}for (int l = 0; l < CRW_LANES; l++) {{",
                    f"{pad}    const double a = {a}[0][l];",
                    f"{pad}    {s}[0][l] = sin(a);", f"{pad}    {c}[0][l] = cos(a);",
                    f"{pad}}}", f"{pad}{cs}[1] = {s}[0];", f"{pad}{cs}[0] = {c}[0];"]
            i += 2
            continue
        line = line.replace("crw_sincos_next(", "crw_lanes_sincos_next(")
        if re.search(r"\b(?!crw_lanes_sincos_next\()\w+\(", line) or "?" in line:
            raise NotImplementedError(f"no lanes version of: {line.strip()}")
        out.append(line)
        i += 1
    return out


def _lanes_function(name, em, arrays, body, root, reads, doc):
    """(prototype with its comment, definition) of ``void name_lanes(const double *V, int
    order, const double *C, double *Y)``: ``name`` for CRW_LANES runs at once, each array
    lane-major (V[CRW_LANES * k + l], C and Y alike, l the run), every run's coefficients
    those of ``name`` to the bit. The vector extension's version (CRW_LANES_VECTOR); else
    a loop of ``name`` over the runs."""
    n_c = f"{name.upper()}_NC"
    size = MAX_ORDER + 1
    proto = f"void {name}_lanes(const double *V, int order, const double *C, double *Y)"
    comment = (f"/* {doc}\n * CRW_LANES runs at once: {name} for each, its arrays lane-major "
               "(V[CRW_LANES * k + l] for\n * run l, C and Y alike); the same coefficients "
               "to the bit. */")
    lanes_reads = [line.replace("const double", "const crw_lanes") for line in reads]
    vector = ["    crw_lanes Vl[MAX], Yl[MAX], Cl[NC];".replace("MAX", str(size)).replace(
                  "NC", n_c),
              "    memcpy(Vl, V, (order - 1) * sizeof *Vl);",
              "    memcpy(Yl, Y, 2 * sizeof *Yl);",
              "    memcpy(Cl, C, sizeof Cl);",
              *(line.replace("= C[", "= Cl[") for line in lanes_reads),
              f"    crw_lanes {declared(em, arrays)};",
              "    for (int k = 0; k + 2 <= order; k++) {",
              *(re.sub(r"\bV\b", "Vl", re.sub(r"\bY\b", "Yl", line))
                for line in _in_lanes(body)),
              f"        Yl[k + 2] = {root}[k] * crw_taylor_recip[k + 1]"
              " * crw_taylor_recip[k + 2];",
              "    }",
              "    memcpy(Y + 2 * CRW_LANES, Yl + 2, (order - 1) * sizeof *Yl);"]
    scalar = [f"    double Vs[{size}], Ys[{size}], Cs[{n_c}];",
              "    for (int l = 0; l < CRW_LANES; l++) {",
              "        for (int k = 0; k + 2 <= order; k++) Vs[k] = V[CRW_LANES * k + l];",
              f"        for (int i = 0; i < {n_c}; i++) Cs[i] = C[CRW_LANES * i + l];",
              "        Ys[0] = Y[l];",
              "        Ys[1] = Y[CRW_LANES + l];",
              f"        {name}(Vs, order, Cs, Ys);",
              "        for (int k = 2; k <= order; k++) Y[CRW_LANES * k + l] = Ys[k];",
              "    }"]
    definition = (f"CRW_SERIES_CLONES\n{proto}\n{{\n#ifdef CRW_LANES_VECTOR\n"
                  + "\n".join(vector) + "\n#else\n" + "\n".join(scalar)
                  + "\n#endif\n}")
    return f"{comment}\n{proto};", definition


class _SquarePrinter:
    """Prints a symbol squared as a product (``w * w``, one rounding), else as ``printer``."""

    def __init__(self, printer):
        self.printer = printer

    def doprint(self, e):
        squares = {p: sp.Symbol(f"{p.base.name} * {p.base.name}")
                   for p in e.atoms(sp.Pow) if p.exp == 2 and isinstance(p.base, sp.Symbol)}
        return self.printer.doprint(e.xreplace(squares))


def linear_basis_function(name, doc, series, output, definitions, printer, unpack_params):
    """(prototype with its comment, definition) of ``void name(const double *p, double *VB)``:
    the Taylor coefficients of a linear combination of the solutions of second-order
    linear ODEs with constant coefficients, one basis vector per initial value.

    ``series`` lists (C array, a1, a0) for y'' = a1 y' + a0 y; their initial values
    (y, y') in that order are the basis inputs, two per series. ``output`` maps
    (series index, derivative order 0..2) to its coefficient in the combination.
    ``definitions`` are (symbol, expression) locals the coefficients use. VB[i * (MAX_ORDER
    + 1) + k], k <= MAX_ORDER - 2, is the k-th coefficient for the i-th input one and the
    others zero."""
    pr = _SquarePrinter(printer)
    n_in = 2 * len(series)
    stride = MAX_ORDER + 1

    def coefficient(a):
        return "" if a == 1 else f"{pr.doprint(a)} * "

    def term(a, y, order):
        return {0: f"{coefficient(a)}{y}[k]", 1: f"{coefficient(a)}(k + 1.0) * {y}[k + 1]",
                2: f"{coefficient(a)}(k + 1.0) * (k + 2.0) * {y}[k + 2]"}[order]

    def joined(terms):
        """Terms summed, a negative one subtracted (a - b is a + (-b) exactly)."""
        out = terms[0]
        for t in terms[1:]:
            out += f" - {t[1:]}" if t.startswith("-") else f" + {t}"
        return out

    inits = [f"{y}[{MAX_ORDER + 2}] = {{ i == {2 * j}, i == {2 * j + 1} }}"
             for j, (y, _, _) in enumerate(series)]
    steps = []
    for y, a1, a0 in series:
        rhs = joined([term(a, y, o) for a, o in ((a1, 1), (a0, 0)) if a != 0])
        steps.append(f"            {y}[k + 2] = ({rhs}) * r;")
    combination = joined([term(a, series[j][0], o) for (j, o), a in output.items() if a != 0])
    used = set().union(*(sp.sympify(e).free_symbols for e in
                         [*(a for _, a1, a0 in series for a in (a1, a0)), *output.values(),
                          *(d for _, d in definitions)]))
    unpack = [line for line in unpack_params if line.split()[2] in {s.name for s in used}]
    proto = f"void {name}(const double *p, double *VB)"
    comment = (f"/* {doc}\n * VB[i * {stride} + k], k = 0..{MAX_ORDER - 2}: the k-th Taylor "
               f"coefficient for the i-th\n * of the {n_in} initial values set to one and the "
               "others to zero.\n */")
    body = [*unpack, *(f"    const double {s.name} = {printer.doprint(d)};"
                       for s, d in definitions),
            f"    for (int i = 0; i < {n_in}; i++) {{",
            f"        double {', '.join(inits)};",
            f"        for (int k = 0; k + 2 <= {MAX_ORDER + 1}; k++) {{",
            "            const double r = crw_taylor_recip[k + 1] * crw_taylor_recip[k + 2];",
            *steps,
            "        }",
            f"        for (int k = 0; k + 2 <= {MAX_ORDER}; k++)",
            f"            VB[{stride} * i + k] = {combination};",
            "    }"]
    return f"{comment}\n{proto};", f"{proto}\n{{\n" + "\n".join(body) + "\n}"
