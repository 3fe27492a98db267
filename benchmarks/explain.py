"""Why each target is met or missed, in words computed from the measured numbers (for docs/performance.md).

One function per target key in :data:`EXPLAIN`; a new benchmark adds its
target's explanation there.
"""

from __future__ import annotations

import math

__all__ = ["EXPLAIN", "explain", "proposals", "stages_text"]


def stages_text(pr: dict, n: int) -> str:
    st = pr.get("stages") or {}
    return "; ".join(f"{k} {v['seconds'] / n * 1e9:.0f} ns ({v['share'] * 100:.0f}%)" for k, v in st.items())


def _outcome_batch_note(bs: dict) -> str:
    rows = bs.get("outcome") or []
    if len(rows) < 2:
        return ""
    best = max(rows, key=lambda r: r["per_second"])
    last = rows[-1]
    if best["batch"] == last["batch"] or best["per_second"] < 1.15 * last["per_second"]:
        return ""
    return (
        f"  Against batch size it peaks at {best['per_second'] / 1e6:.1f} M/s for {best['batch']:.0e} collisions per call "
        f"and falls to {last['per_second'] / 1e6:.1f} M/s at {last['batch']:.0e} (factor "
        f"{best['per_second'] / last['per_second']:.1f}): `outcome` works in chunks of `dustmap.model.classify.CHUNK` "
        "collisions like `classify`, so the drop is the cost of allocating and first touching the result "
        "arrays of all three branches (about 0.3 kB per collision) and the out-of-cache copies into them."
    )


def _classify_throughput(res: dict) -> str:
    t = res["targets"]
    cl, bsc = res["classify"], res["batch_scaling"]
    ops = res.get("numpy_op_ns", {})
    ns = 1e9 / cl["per_second"]
    nprof = res["profiles"]["classify"]["n"]
    opstxt = ", ".join(f"`{k}` {v:.2f}" for k, v in ops.items())
    return (
        f"{ns:.0f} ns per collision.  Per collision (profile of {nprof:.0e}, cProfile adds a little): "
        f"{stages_text(res['profiles']['classify'], nprof)}.  "
        "`classify` works chunk by chunk: order the bodies, type them, sort the chunk by type, evaluate each "
        "type's thresholds (radii, reduced mass and radius, fractional powers) and its rule cascade with whole-array "
        "numpy operations, scatter back, add growth colours.  No single numpy operation dominates: the largest "
        "stage, the thresholds and cascades, is itself spread over about ten threshold functions and the "
        "rule cascade; the time is the sum of a few dozen elementwise passes.  For scale, on this machine "
        "one pass costs (ns per element, 65536 "
        f"doubles): {opstxt}."
        + ("" if t["classify_throughput"]["pass"] else
           f"  The target needs {1e9 / t['classify_throughput']['target']:.0f} ns, {ns - 1e9 / t['classify_throughput']['target']:.0f} ns less.")
        + (f"  The same code reaches {bsc['peak_per_second'] / 1e6:.1f} M/s on batches of {bsc['peak_batch']:.0e} "
           "(right panel of the chart): a batch of 1e7 also allocates and first touches ~0.5 GB of result "
           "arrays and works out of cache when it copies the chunks' results into them."
           if bsc["peak_per_second"] > cl["per_second"] * 1.03 else "")
    )


def _classify_vs_scalar(res: dict) -> str:
    t = res["targets"]
    cl, orc = res["classify"], res["oracle"]
    ops = res.get("numpy_op_ns", {})
    ns = 1e9 / cl["per_second"]
    need = orc["per_collision_s"] / 100 * 1e9
    return (
        f"The oracle is plain Python at {orc['per_collision_s'] * 1e6:.2f} us per collision "
        f"({orc['per_second'] / 1e3:.0f} k/s): it computes only the thresholds of the collision's own panel and stops "
        "at the first rule that holds, so it is a lean scalar baseline.  The ratio is the vectorized per-collision "
        f"time ({ns:.0f} ns) against it: {orc['ratio']:.0f}x"
        + (f".  100x means {need:.0f} ns per collision ({100 / orc['per_collision_s'] / 1e6:.0f} M/s), "
           f"{ns / need:.1f}x faster than now.  The fractional powers alone (two cube roots for the radii, "
           "three powers for Eqs. S2_threshold/centrifugal: ~5 passes of `x ** (1/3)`, "
           f"{5 * ops.get('x ** (1/3)', float('nan')):.0f} ns) would take a large part of that budget, and every other "
           "stage of the table would have to nearly vanish; within numpy that is not realistic, a compiled "
           "kernel is (see below)."
           if not t["classify_vs_scalar"]["pass"] else ".")
        + f"  Agreement of the two on the subsample (type and outcome labels): {orc['agreement'] * 100:.2f}%."
        + _kernel_vs_oracle(res)
    )


def _kernel_vs_oracle(res: dict) -> str:
    """The same ratio for the compiled kernel (``dustmap[fast]``), where it was measured."""
    k = res.get("kernel") or {}
    if not k.get("available") or not k.get("speed"):
        return ""
    big = max(k["speed"], key=lambda s: s["n"])
    ratio = res["oracle"]["per_collision_s"] * 1e9 / big["kernel_ns"]
    return (f"  With the compiled kernel (`dustmap[fast]`, {big['kernel_ns']:.1f} ns per collision at {big['n']:.0e}) the "
            f"ratio is {ratio:.0f}x; the target's verdict is the numpy path's, which every install has.")


def _outcome_throughput(res: dict) -> str:
    bsc = res["batch_scaling"]
    return (
        f"{1e9 / res['outcome']['per_second']:.0f} ns per collision: `outcome` is `classify` plus the products of every "
        "branch (both outcomes of a probabilistic rule and the B1 breakup variant), each branch computed on the "
        f"collisions that have it.  Per collision: {stages_text(res['profiles']['outcome'], res['profiles']['outcome']['n'])}."
        + _outcome_batch_note(bsc)
    )


def _peak_memory_batch(res: dict) -> str:
    m = res["memory"]
    return (
        f"The CLI batch path holds one chunk of {m.get('cli_chunk_rows', 100000)} rows at a time: {m['cli_batch_peak_mib']:.0f} MiB peak for "
        f"{m['n']:.0e} collisions ({m['cli_input_mib']:.0f} MiB input, {m['cli_output_mib']:.0f} MiB output file), against "
        f"{m['cli_single_collision_peak_mib']:.0f} MiB for a single-collision command (the interpreter and imports).  "
        f"A library loop over caller-made chunks of 100000 peaks at {m['library_chunked_peak_mib']:.0f} MiB; one "
        f"`classify` call on all {m['n']:.0e} in-memory arrays at {m['library_whole_batch_peak_mib']:.0f} MiB (inputs "
        "and outputs are whole arrays; the temporaries stay chunked)."
    )


def _panel_2000(res: dict) -> str:
    pn = res["panels"]
    return (
        f"Slowest panel {pn['slowest']} ({pn['slowest_median_s'] * 1e3:.0f} ms, median of {pn['repeats']}); "
        + ", ".join(f"{k} {v['median_s'] * 1e3:.0f}" for k, v in pn["per_panel"].items())
        + " ms.  Thresholds are computed once per mass row; per pixel only the rule comparisons and the growth lookup remain."
    )


def _map_all_png(res: dict) -> str:
    mp = res["profiles"].get("map_all")
    return (
        f"{res['map_all']['median_s']:.2f} s wall for start-up, the exact geometry of the eight panels (vector paths), "
        "region labels, threshold lines, experiment boxes and the PNG"
        + (": " + "; ".join(f"{k} {v['seconds']:.2f} s ({v['share'] * 100:.0f}%)" for k, v in mp["stages"].items()) + "."
           if mp else " (quick mode: not profiled).")
    )


def _startup_ratio(res: dict) -> str:
    st = res["startup"]
    return (
        f"Baseline `python -c \"import numpy, click, yaml, rich\"` {st['baseline_s'] * 1e3:.0f} ms; worst case "
        f"{st['worst']} at {st['worst_ratio']:.2f}x (median of {st.get('repeats', '?')} fresh processes, {st.get('source', '')})."
    )


def _exact_all_panels(res: dict) -> str:
    ex = res["exact"]
    per = ex["panels"]
    return (
        f"{ex['all_seconds'] * 1e3:.1f} ms median ({ex['all_best_seconds'] * 1e3:.1f} ms best of {ex['all_repeats']}) for "
        "all eight panels: the candidate curves read from the rule tables' atoms, "
        "slab lines and crossings (a few vectorized evaluations of the thresholds), one vectorized classification of "
        f"all trapezoids (5 points each; {sum(d['n_trapezoids'] for d in per.values())} trapezoids over "
        f"{len(per)} panels of the accuracy study), the merge into polygons in pure Python, and the label anchors "
        "(exact for convex polygons, a batched polylabel search otherwise).  Per panel (accuracy study, with anchors): "
        + ", ".join(f"{k} {v['seconds'] * 1e3:.1f}" for k, v in per.items()) + " ms.  No pixel is evaluated."
    )


def _exact_boundary_error(res: dict) -> str:
    ex = res["exact"]
    return (
        f"Worst of the {len(ex['panels'])} panels: {ex['err_max_dex']:.1e} dex in the log10 v - log10 m plane "
        f"({ex['err_line_max_dex']:.1e} dex along the reference lines); the reference itself is bisected to "
        f"2^-34 of a scan step, so this is the reference's precision, not the geometry's (crossings are polished to "
        f"1e-14 dex).  Reference: {ex['reference']}."
    )


def _single(res: dict) -> str:
    s = res["single"]
    t = s["per_call_s"]
    return (
        f"One collision per call, Python floats, {s['n']} collisions of the sample, the loops taking turns: oracle "
        f"{t['oracle'] * 1e6:.2f} us, `classify` {t['classify'] * 1e6:.2f} us ({s['classify_vs_oracle']:.2f}x), "
        f"`outcome` {t['outcome'] * 1e6:.2f} us ({s['outcome_vs_oracle']:.2f}x), `classify` without params "
        f"{t['classify_default'] * 1e6:.2f} us ({s['default_vs_explicit']:.2f}x).  The scalar path "
        "(dustmap/model/scalar.py) runs the compiled rule table of the collision's own panel with early exit and "
        "thresholds in `math`; what remains above the oracle is the price of the result objects (a Classification "
        "of 14 numpy scalars costs ~1 us to make) and of the bit-identical products (numpy's transcendental functions "
        "on floats, ~100-400 ns a call).  `outcome` runs every branch's products functions in the call but makes a "
        "branch's Products (two (3,) arrays and a dict of numpy scalars, ~1 us) when it is first read "
        "(dustmap/model/pending.py): this time holds none of them; a caller adds ~1-2 us per branch it reads."
        + (f"  What a caller pays with the reads: a Monte Carlo step (`outcome`, `dustmap.draw` of one branch, its "
           f"products read) {t['outcome_drawn'] * 1e6:.2f} us ({s['outcome_drawn_vs_oracle']:.2f}x the oracle); "
           f"`outcome` with all three branches read {t['outcome_all_read'] * 1e6:.2f} us "
           f"({s['outcome_all_read_vs_oracle']:.2f}x).  The target's number is the call alone."
           if "outcome_drawn" in t else "")
    )


def _pairs(res: dict) -> str:
    q = res["pairs"]
    t = q["per_pair_s"]
    d = q["dustpy"]
    return (
        f"{q['n']:.0e} pairs of the sample prepared in {q['prepare_s']:.2f} s (at most {q['breakpoints_max']} velocity "
        f"breakpoints per pair; {q['polygon_pairs']} pairs whose outcome depends on the Exp 18 polygon, their crossings "
        f"among the breakpoints); full `classify` {t['classify'] * 1e9:.1f} ns per collision, `Pairs.classify(v, out=)` "
        f"{t['pairs'] * 1e9:.1f} ns: {q['ratio']:.3f}x.  DustPy-shaped ({d['pairs']} pairs, {d['steps']} steps): "
        f"{d['ns_per_pair_step']:.1f} ns per pair and step against {d['classify_ns_per_pair_step']:.1f} ns for classify.  "
        "Per chunk of 2^16 pairs a call copies and checks the velocities (a copy, two reductions), does three whole-array "
        "numpy operations per breakpoint row (compare, multiply the XOR bytes by the 0-or-1 comparison, XOR into the two "
        "packed outcome bytes), unpacks the four int8 outputs and writes the probabilities; the polygon pairs check the "
        "crossings' guard bands and the pairs with a probability set it, on chunk-local subsets.  That is ~25 numpy "
        "passes of ~0.1-0.8 ns per pair, "
        "and ~60 bytes per pair from and to memory (velocities in and out, 8 bytes per breakpoint row, 2 per XOR row, "
        "the outputs, the probability): at 1e6 pairs it is bound by memory traffic and numpy's per-pass cost, not by "
        "arithmetic."
    )


def _kernel_speedup(res: dict) -> str:
    k = res.get("kernel") or {}
    if not k.get("available"):
        return "Not measured: numba is not installed."
    sp = "; ".join(f"{s['n']:.0e} collisions: numpy {s['numpy_ns']:.1f} ns, kernel {s['kernel_ns']:.1f} ns per collision ({s['speedup']:.2f}x)" for s in k["speed"])
    f, o = k["first_use"], k["open_share"]
    be = k.get("break_even_batch")
    return (
        f"`dustmap.classify` with `DUSTMAP_KERNEL=numba` against `=numpy`, the same collisions, taking turns: {sp}.  "
        f"Mismatches on the whole sample ({k['n_large']:.0e}, every field of the Classification): {sum(k['mismatches'].values())} "
        "(the equality holds for every input: docs/model.md Sect. 8).  The kernel is one branch-free loop over the "
        "collisions, generated from the rule tables and vectorized by LLVM: per collision one cube root (Newton steps "
        "on the bits), three divisions and a square root, the rest comparisons and selects.  It leaves "
        f"{o['values'] * 100:.2f}% of the collisions to numpy's polygon flags or P_stick and {o['numpy'] * 100:.4f}% to the "
        "whole numpy path (guard bands, finished per part of 2^18 collisions while in cache).  What remains is "
        "memory traffic: 40 bytes read and 47 bytes of new result arrays written per collision, whose first touch "
        "(page faults) is a large part of both paths at 1e7.  First use in a process: "
        f"`import numba` {f['import_numba_s']:.2f} s; loading the cached kernel (import included) {f['cached_load_s']:.2f} s; "
        f"compiling it into an empty cache {f['compile_s']:.1f} s (once per machine and kernel source).  "
        + (f"One batch repays the cached load from {be:.1e} collisions (`auto` loads the kernel from "
           f"`kernel.COLD_MIN` = {k['cold_min']:.1e}; once loaded it is used from `kernel.WARM_MIN` = {k['warm_min']})." if be else "")
    )


def _pairs_kernel(res: dict) -> str:
    q = (res.get("kernel") or {}).get("pairs")
    if not q:
        return "not measured here (numba is not installed)."
    t = q["per_pair_s"]
    return (
        f"{q['n']:.0e} prepared pairs, new velocities, `out=`: compiled pass {t['kernel'] * 1e9:.1f} ns per pair, numpy pass "
        f"{t['numpy'] * 1e9:.1f} ns, full `classify` {t['classify'] * 1e9:.1f} ns: {q['ratio']:.3f}x (numpy pass {q['numpy_ratio']:.3f}x); "
        f"mismatches {q['mismatches']}.  One loop over the same tables as the numpy pass, vectorized: per breakpoint row "
        "it compares the float32 bits of v and of the breakpoint (exact two float32 steps apart or more; a pair within "
        "one step is redone in float64, a polygon pair in log10 v) and XORs the outcome change in; it also copies the "
        "velocities and sets the probabilities to 1 (a second loop sets those of the pairs with one).  It reads ~34 "
        "bytes per pair (the velocity, 4 bytes per breakpoint row, 2 per XOR row and 2 for the lowest interval) and "
        "writes ~20 (v, p_label, the four outputs): at 1e6 pairs memory-bound."
    )


def _batch(name: str):
    """Explanation of one batch-format target: its time, bytes per row and the write floor of those bytes."""

    def text(res: dict) -> str:
        b = res.get("batch_formats") or {}
        f = (b.get("formats") or {}).get(name)
        if f is None:
            return "not measured."
        floor = f.get("write_floor_s")
        out = (
            f"`dustmap classify --input in.npz -o out` ({name}) on {b['n']:.0e} rows: {f['seconds']:.2f} s against "
            f"{f.get('library_s', b['library_s']):.3f} s for the library's `classify` of the same rows, run in turn with it ({f['ratio']:.3f}x), "
            f"{f['bytes_per_row']:.0f} bytes per row."
        )
        if floor is not None:
            out += (
                f"  Writing those bytes alone (in memory, to a new file in the same folder, renamed) takes {floor:.2f} s, "
                f"so no formatting could bring this format above {f['ratio_at_most']:.2f}x on this disk."
            )
        if f.get("user_s") is not None:
            out += f"  The command's CPU time: {f['user_s']:.2f} s user, {f['system_s']:.2f} s system."
            pages = b.get("pages")
            if pages and f["seconds"] > 2 and pages["cold_ns_per_byte"] > 4 * pages["warm_ns_per_byte"]:
                out += (
                    f"  Much of the system time can be first touches of pages: a command running longer than ~2 s on this "
                    f"machine can write into pages its VM has handed back to the host (free page reporting), "
                    f"{pages['cold_ns_per_byte']:.1f} ns a byte against {pages['warm_ns_per_byte']:.2f} ns for pages "
                    f"freed just before (the write floor's case); the user time alone is "
                    f"{f.get('library_s', b['library_s']) / f['user_s']:.3f}x the library's."
                )
        return out + _BATCH_WHY.get(name, "")

    return text


#: what each batch format's remaining time is, beyond the numbers.
_BATCH_WHY = {
    "npz": "  The archive is written in one pass: int8 codes with legends, each chunk's columns straight into their "
           "place in the ZIP64 file, one `os.pwrite` of each array's buffer (no second copy); the input's stored "
           "members are read in place (one `os.preadv` per chunk and member) and their CRC-32s combined without "
           "re-reading.  Every byte read or written is checksummed once, by libdeflate's CRC-32 where the system "
           "has it (~5x zlib 1.2's; dustmap/io/crc32.py).  Beyond the library's own chunks the time is the "
           "page-cache copies (the write floor and the read of the input) and building the output columns "
           "from the Classification (~10 ns a row).",
    "csv": "  The float columns (the echoed input: five floats of up to 24 characters per row) are formatted "
           "exactly as `repr` would, vectorized: the shortest digits proven per element (dustmap/io/floatdigits.py), "
           "then each float's whole text (point, zeros of 0.00123, exponent suffix and comma) in one cell from a "
           "template per exponent and digit count (dustmap/io/floatfmt.py), and the rows joined from those "
           "fixed-width byte cells (dustmap/io/textrows.py): some 80 whole-array numpy steps per float (about "
           "0.35 s of the 5e6 echoed floats) plus the byte-proportional join (the cells laid side by side, then "
           "their NUL padding deleted by `bytearray.translate`, about 0.2 s).",
    "csv --no-echo": "  Without the echo only the probabilities (few distinct values, formatted once) and the codes "
                     "remain: the join of the cells dominates.",
    "jsonl": "  Each line is a self-describing record of the JSON contract (docs/cli.md): the meta (schema, version, "
             "parameter set and digest), the input echo, both bodies, the outcome list; about 760 bytes.  The text "
             "is built column-wise without a Python loop per row (byte-identical to `json.dumps` of each record), "
             "but its byte-proportional steps (joining the cells, inserting the meta after each newline, splicing "
             "the longer outcome lists) cost ~2 ns per byte, ~1.5 s per 1e6 rows, before any write.  What 0.1x "
             "(10x the library's time) would have to hold, measured in one run on 2026-12-16: the exact text "
             "of the five echoed floats alone takes 3.8x the library's time, writing the 760 bytes a row "
             "(the write floor above) ~2.3x, the classification itself 1x; so the line's text would have to "
             "be joined in under ~3x, 0.3 ns a byte, which is one memory copy, not the two or more passes "
             "(lay the cells out, squeeze their padding) numpy needs.  A leaner "
             "schema would not reach 0.1x with the echo either: a flat object of the CSV columns per line (~340 "
             "bytes, no meta; a prototype with the CSV writer's cells, not shipped) takes ~13x the library's time "
             "for its text alone, the five echoed floats being most of it.  Why the lines stay whole records: "
             "docs/cli.md (JSON lines) and decision D26 (docs/model.md).",
    "jsonl --no-echo": "",
}


#: target key -> explanation function.
EXPLAIN = {
    "kernel_speedup": _kernel_speedup,
    "pairs_kernel_vs_classify": _pairs_kernel,
    "single_classify_vs_oracle": _single,
    "single_outcome_vs_oracle": _single,
    "default_params_overhead": _single,
    "pairs_vs_classify": _pairs,
    "classify_throughput": _classify_throughput,
    "classify_vs_scalar": _classify_vs_scalar,
    "outcome_throughput": _outcome_throughput,
    "peak_memory_batch": _peak_memory_batch,
    "panel_2000": _panel_2000,
    "map_all_png": _map_all_png,
    "exact_all_panels": _exact_all_panels,
    "exact_boundary_error": _exact_boundary_error,
    "startup_ratio": _startup_ratio,
    "batch_npz": _batch("npz"),
    "batch_csv": _batch("csv"),
    "batch_csv_no_echo": _batch("csv --no-echo"),
    "batch_jsonl": _batch("jsonl"),
}


def explain(res: dict) -> dict[str, str]:
    """Where the time goes / why a target is missed, per target present in ``res["targets"]``."""
    return {key: EXPLAIN[key](res) if key in EXPLAIN else "" for key in res["targets"]}


def proposals(res: dict) -> list[str]:
    t = res["targets"]
    if t["classify_throughput"]["pass"] and t["classify_vs_scalar"]["pass"]:
        return []
    top = res["profiles"]["classify"]["top"][0]
    ops = res.get("numpy_op_ns", {})
    ns = 1e9 / res["classify"]["per_second"]
    gap = ns - 1e9 / t["classify_throughput"]["target"]
    L = [
        "### Missed classification target(s): what would close the gap",
        "",
        "The benchmark does not change the classification code.  In the profile no single function has more than "
        f"{top['share'] * 100:.0f}% of the own time (`{top['function'].split('(')[-1].rstrip(')')}`); the cost is the sum of "
        "many whole-array passes.  Options for the owner of `dustmap/model/classify.py` and `dustmap/model/panels.py`:",
        "",
    ]
    if not t["classify_throughput"]["pass"]:
        L.append(
            f"* 10 M/s: the gap is {gap:.0f} ns per collision, the cost of about {gap / ops.get('np.where(mask, x, y)', math.nan):.1f} "
            f"`np.where` or {gap / ops.get('x ** (1/3)', math.nan):.1f} `x ** (1/3)` passes (see the costs above).  Candidates from the stage table: input validation, body ordering "
            "(`order_bodies`: two `np.where` and two min/max), the growth colours, and the gathers and scatters "
            "of the sort by type.  Two other changes were tried once during development on this machine (not "
            "part of this run) and changed the throughput by 2% or less: a branch-free rule cascade "
            "(`np.maximum` over `condition * (K - k)`) in place of the `np.where` chain of `evaluate_panel`, and "
            "internal chunk sizes from 8192 to 1048576 instead of 65536."
        )
    if not t["classify_vs_scalar"]["pass"]:
        L.append(
            "* 100x the scalar oracle: trimming passes is not enough.  It needs a compiled per-collision kernel "
            "(numba, or a small C/Cython extension; a new dependency) that walks each collision's rule list with "
            "early exit, as the oracle does, and computes only the thresholds that the rules reach."
        )
    L.append("")
    return L
