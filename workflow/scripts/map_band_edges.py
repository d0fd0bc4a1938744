"""Rule map_band_edges: the exact edge of every bounded band over the map's k_n axis, against where the map's
simulations stop settling."""

from squeal_delay.io import read_columns, redirect_output, write_csv, write_json
from squeal_delay.maps import band_edges_vs_map, map_axes
from squeal_delay.orbits import AXIS_EDGE_COLUMNS, band_edges_over_coupling

with redirect_output(snakemake.log[0]):
    s = snakemake.params.specs
    spec, mode = s["maps"].map, s["mode"]
    values, _ = map_axes(spec)
    couplings = values if spec.parameter == "coupling" else [mode.coupling_per_s2]  # N0 does not move an edge
    rows = band_edges_over_coupling(mode, s["maps"].contact, couplings, spec.tau_min_s, spec.tau_max_s, print)
    write_csv(snakemake.output.table, AXIS_EDGE_COLUMNS, rows)
    if spec.parameter == "coupling":
        summary = band_edges_vs_map(rows, read_columns(snakemake.input[0]))
    else:
        summary = {"note": "a preload map: the edges do not depend on N0 (one row, at the mode's k_n)"}
    write_json(snakemake.output.summary, summary)
