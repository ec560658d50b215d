#!/usr/bin/env python3
"""Writes the bad-input corpus: small broken state files made from three good ones (valid.xml, a new state;
valid_running.xml, a state written after a run, with <Events> and <Cells>; valid_lists.xml, a NeighbourList
state after a run, with <Centres>; valid_dsmc.xml, a sheared DSMC state of 16 samples in mid-step), and
cases.tsv, which says for each
file what the one-line error must name. Deterministic (gzip without time stamp), so the committed files are
exactly what this script writes:

    python3 tests/bad_input/make_corpus.py            # rewrite the corpus in tests/bad_input/
    python3 tests/bad_input/make_corpus.py --check    # fail if the committed corpus is stale
    python3 tests/bad_input/make_corpus.py --out DIR  # write it elsewhere

tests/cli/bad_input.sh runs `run`, `info`, `check` and `edit` on every file; tests/fuzz/run.sh seeds the
fuzzer with them.
"""
import gzip
import io
import os
import re
import sys

HERE = os.path.dirname(os.path.abspath(__file__))


def gz(data: bytes) -> bytes:
    out = io.BytesIO()
    with gzip.GzipFile(fileobj=out, mode="wb", mtime=0, filename="") as f:
        f.write(data)
    return out.getvalue()


def replace(text: str, old: str, new: str, count: int = 1) -> str:
    assert old in text, f"corpus generator: '{old}' not found"
    return text.replace(old, new, count)


def particle_row(text: str, i: int, column: int, value: str) -> str:
    """Sets column `column` of particle row i (id i) in <Particles>."""
    head, rest = text.split("<Particles", 1)
    open_tag, body = rest.split(">", 1)
    rows, tail = body.split("</Particles>", 1)
    lines = rows.split("\n")
    for k, line in enumerate(lines):
        fields = line.split()
        if fields and fields[0] == str(i):
            fields[column] = value
            lines[k] = " ".join(fields)
            break
    else:
        raise AssertionError(f"no particle {i}")
    return head + "<Particles" + open_tag + ">" + "\n".join(lines) + "</Particles>" + tail


def cases():
    V = open(os.path.join(HERE, "valid.xml")).read()
    W = open(os.path.join(HERE, "valid_running.xml")).read()
    N = open(os.path.join(HERE, "valid_lists.xml")).read()
    D = open(os.path.join(HERE, "valid_dsmc.xml")).read()
    # (file name, bytes, [substrings the error must contain besides the file name]). A last "@run,check" says
    # the state is well formed but cannot run: `info` describes it and `edit` may repair it.
    c = []
    add = lambda name, data, *expect: c.append((name, data.encode() if isinstance(data, str) else data, list(expect)))

    # Not a state file at all.
    add("empty.xml", "", "empty")
    add("empty.xml.gz", b"", "empty")
    add("not_gzip.xml.gz", V, "not a gzip file")
    add("truncated.xml.gz", gz(V.encode())[:300], "truncated")
    corrupt = bytearray(gz(W.encode()))
    corrupt[len(corrupt) // 2] ^= 0xFF
    add("corrupt.xml.gz", bytes(corrupt), "corrupt gzip")
    crc = bytearray(gz(V.encode()))
    crc[-8] ^= 0x01  # the CRC-32 of the trailer
    add("bad_checksum.xml.gz", bytes(crc), "corrupt gzip")
    add("binary.xml", bytes(range(256)) * 4, "not a Ricochet state file")
    add("malformed.xml", replace(V, "</Particles>", ""), "malformed XML", "line")
    add("unclosed_attribute.xml", replace(V, 'alpha="0.9"', 'alpha="0.9'), "malformed XML")
    add("deep_nesting.xml.gz", gz(("<Ricochet version=\"1\">" + "<a>" * 200000 + "</a>" * 200000 + "</Ricochet>").encode()),
        "nested")
    add("not_ricochet.xml", '<?xml version="1.0"?>\n<Simulation version="1"/>\n', "no <Ricochet> root")
    add("wrong_version.xml", replace(V, 'version="1"', 'version="2"'), 'version="2"', "format version 1")
    add("missing_version.xml", replace(V, ' version="1"', ""), "version")
    add("missing_clock.xml", re.sub(r" <Clock[^>]*/>\n", "", V), "<Clock>")

    # Plugins and their parameters.
    add("unknown_interaction.xml", replace(V, 'type="HardSphere"', 'type="HardSpheres"'),
        "HardSpheres", "known:", "did you mean 'HardSphere'")
    add("unknown_output.xml", replace(V, 'type="Thermo"', 'type="Thermal"'), "Thermal", "known:",
        "did you mean 'Thermo'")
    add("unknown_parameter.xml", replace(V, 'alpha="0.9"', 'alhpa="0.9"'), "alhpa", "did you mean 'alpha'")
    add("missing_required.xml", replace(V, ' lz="6"', ""), "lz", "required parameter is missing")
    add("alpha_out_of_range.xml", replace(V, 'alpha="0.9"', 'alpha="1.5"'), "alpha", "1.5", "outside [0, 1]")
    add("alpha_nan.xml", replace(V, 'alpha="0.9"', 'alpha="nan"'), "alpha", "'nan' is not a finite number")
    add("alpha_text.xml", replace(V, 'alpha="0.9"', 'alpha="high"'), "alpha", "'high' is not a number")
    add("shear_without_shear.xml", replace(V, 'type="Thermo" block_collisions="0"', 'type="Shear"'),
        "<Output type=\"Shear\">", "sheared dynamics")
    add("negative_box.xml", replace(V, 'lx="6"', 'lx="-6"'), "lx", "-6")
    add("zero_box.xml", replace(V, 'ly="6"', 'ly="0"'), "ly", "positive")
    add("box_too_small_for_cells.xml",
        replace(V, '<Neighbourhood type="CellList" min_cell_width="0"/>',
                '<Neighbourhood type="CellList" min_cell_width="2.5"/>'), "CellList", "too small", "@run,check")

    # Species.
    add("negative_mass.xml", replace(V, 'mass="1"', 'mass="-1"'), "<Species #0>", "mass -1 must be positive")
    add("zero_diameter.xml", replace(V, 'diameter="1"', 'diameter="0"'), "diameter 0 must be positive")
    add("no_species.xml", re.sub(r"  <Species [^>]*/>\n", "", V), "no species")
    add("undefined_species.xml", particle_row(V, 6, 1, "1"), "particle 6", "species 1 is not defined")

    # Clock and generator.
    add("time_inf.xml", replace(V, 'now="0"', 'now="inf"'), "<Clock>", "now", "not a finite number")
    add("negative_collisions.xml", replace(V, 'collisions="0"', 'collisions="-5"'), "<Clock>", "collisions", "-5")
    add("bad_random_state.xml", replace(V, 'engine="mt19937_64"></Random>', 'engine="mt19937_64">1 2 3</Random>'),
        "<Random>", "generator state")

    # Particles.
    add("position_nan.xml", particle_row(V, 5, 2, "nan"), "particle 5", "column x", "not a finite number")
    add("velocity_inf.xml", particle_row(V, 7, 6, "inf"), "particle 7", "column vy", "not a finite number")
    add("velocity_huge.xml", particle_row(V, 7, 6, "1e308"), "particle 7", "too large")
    add("position_text.xml", particle_row(V, 3, 4, "north"), "particle 3", "column z", "'north' is not a number")
    add("overlap.xml", particle_row(V, 4, 2, "1.25"), "particles 0 and 4 overlap", "0.5")
    add("outside_box.xml", particle_row(V, 9, 2, "7.5"), "particle 9", "outside the box", "x = 7.5")
    add("negative_time.xml", particle_row(V, 2, 8, "-1e300"), "particle 2", "time")
    add("duplicate_id.xml", particle_row(V, 3, 0, "2"), "id 2", "duplicate")
    add("count_too_large.xml", replace(V, 'count="16"', 'count="17"'), "count=17", "16 particle rows")
    add("count_huge.xml", replace(V, 'count="16"', 'count="9000000000000000000"'), "count=9000000000000000000")
    add("count_negative.xml", replace(V, 'count="16"', 'count="-1"'), "count=-1")
    add("short_row.xml", replace(V, "11 0 3.75 4.5 4.5 -0.75 -0.75 -1 0 0", "11 0 3.75 4.5 4.5 -0.75"),
        "particle 11")
    add("wrong_columns.xml", replace(V, 'columns="id species x y z', 'columns="id species y x z'), "columns=")

    # Saved events and cells (a state written after a run).
    add("events_without_cells.xml", re.sub(r"  <Cells>.*?</Cells>\n", "", W, flags=re.S), "<Cells>")
    add("events_bad_partner.xml", re.sub(r"\n1 ([0-9.e+-]+) 1 10 ", r"\n1 \1 1 99 ", W, count=1),
        "particle 1", "partner 99")
    add("events_bad_kind.xml", re.sub(r"\n2 ([0-9.e+-]+) 1 ", r"\n2 \1 7 ", W, count=1), "kind 7")
    add("events_time_nan.xml", re.sub(r"\n3 [0-9.e+-]+ 1 ", "\n3 nan 1 ", W, count=1), "row 3", "not a finite number")
    add("events_missing_row.xml", re.sub(r"\n15 [^\n]*\n</Events>", "\n</Events>", W), "15 event rows")
    add("cells_outside_grid.xml", re.sub(r"<Cells>\n8 ", "<Cells>\n99999 ", W), "cell 99999", "particle 0", "@run,check")
    add("cells_count.xml", re.sub(r"<Cells>\n8 ", "<Cells>\n", W), "<Cells>", "16 cell indices")
    add("centre_outside_box.xml", re.sub(r"<Centres>\n[0-9.e+-]+ ", "<Centres>\n-0.75 ", N, count=1),
        "<Centres> row 1", "x = -0.75", "outside the box", "@run,check")

    # Physics that is valid value by value and wrong as a whole; runs that cannot advance.
    def sheared(text, rate="1", offset="0", dynamics="SLLOD"):
        text = replace(text, '<Boundary type="Periodic" lx="6" ly="6" lz="6"/>',
                       f'<Boundary type="LeesEdwards" lx="6" ly="6" lz="6" shear_rate="{rate}" offset="{offset}"/>')
        return replace(text, '<Dynamics type="Newtonian"/>', f'<Dynamics type="{dynamics}"/>')
    add("shear_rate_huge.xml", sheared(V, rate="1e300"), "<Boundary type=\"LeesEdwards\">", "shear_rate: 1e+300", "overflow")
    add("offset_without_shear.xml", sheared(V, rate="0", offset="3", dynamics="Newtonian"), "offset: 3 with shear_rate 0")
    # Particles 0 and 10 touch only through the image across the y faces, displaced by the offset 3.
    add("overlap_across_sliding_face.xml", particle_row(particle_row(sheared(V, offset="3"), 0, 3, "0.2"), 10, 3, "5.9"),
        "particles 0 and 10 overlap", "0.7")
    add("newtonian_in_sliding_box.xml", sheared(V, dynamics="Newtonian"), "<Dynamics type=\"Newtonian\">",
        "--shear-rate 1", "@run,check,edit")
    slow = V
    for i in range(16):
        for column in (5, 6, 7): slow = particle_row(slow, i, column, "1e-300")
    add("velocities_tiny.xml", slow, "every velocity component is below 1e-100", "@run,check")
    add("dsmc_dt_tiny.xml", replace(D, 'dt="0"', 'dt="1e-300"'), "EnskogDSMC", "dt: 1e-300", "candidate pairs per step")
    add("dsmc_candidates_left.xml", re.sub(r'candidates_left="[0-9-]+"', 'candidates_left="1000000000000"', D),
        "candidates_left: 1000000000000", "more than a step draws")
    add("dsmc_next_time_far.xml", re.sub(r'next_time="[^"]+"', 'next_time="1e300"', D), "next_time: 1e+300",
        "more than one time_step")
    add("dsmc_shear_huge.xml", replace(D, 'type="ShearedSamples" shear_rate="1"', 'type="ShearedSamples" shear_rate="1e300"'),
        "<Dynamics type=\"ShearedSamples\">", "shear_rate: 1e+300")
    return c


def main():
    args = sys.argv[1:]
    check = "--check" in args
    out = HERE
    if "--out" in args:
        out = args[args.index("--out") + 1]
        os.makedirs(out, exist_ok=True)
    table = ["# file\tsubstrings the one-line error must contain (besides the file name), tab-separated;"
             " @COMMANDS: only these must fail (default: run,info,check,edit)"]
    stale = []
    for name, data, expect in cases():
        table.append("\t".join([name] + expect))
        path = os.path.join(out, name)
        if check:
            if not os.path.exists(path) or open(path, "rb").read() != data: stale.append(name)
        else:
            with open(path, "wb") as f: f.write(data)
    table = ("\n".join(table) + "\n").encode()
    tsv = os.path.join(out, "cases.tsv")
    if check:
        if not os.path.exists(tsv) or open(tsv, "rb").read() != table: stale.append("cases.tsv")
        if stale:
            sys.exit("bad-input corpus is stale (run python3 tests/bad_input/make_corpus.py): " + ", ".join(stale))
    else:
        with open(tsv, "wb") as f: f.write(table)


if __name__ == "__main__":
    main()
