"""Where the pipeline's results live: the one definition of the layout under ``results/``.

The Snakemake rules, the command line (``squeal-delay sweep|chart|map --results-dir``) and the reproducibility
check all take their paths from :class:`ResultsLayout`. A file name carries a *run name* (a name or index from the
config, a mode or recording name from its sheet), never a number to be parsed back: the values a file was made with
travel to its job in the typed specs and are recorded in the file's metadata (:func:`squeal_delay.io.write_columns`).

Each method returns a path as text (``/``-separated, under :attr:`ResultsLayout.root`); a method given a
Snakemake wildcard such as ``"{run}"`` returns the rule's pattern.
"""

from __future__ import annotations

from dataclasses import dataclass

__all__ = ["ResultsLayout", "RESULTS"]


@dataclass(frozen=True)
class ResultsLayout:
    """The results layout under ``root`` (``"results"`` for the pipeline, ``--results-dir`` for the CLI)."""

    root: str = "results"

    def path(self, *parts: str) -> str:
        """``root/part/part...``."""
        return "/".join((self.root.rstrip("/"), *parts))

    # -- Sec. 3.2-3.4: sweeps and charts --------------------------------------------------------------------
    def sweep(self, parameter: str) -> dict[str, str]:
        """The sweep of τ* and the onset frequency over ``parameter`` (Figs 7-10): ``csv`` and ``json``."""
        stem = self.path("sweeps", f"min_delay_vs_{parameter}")
        return {"csv": f"{stem}.csv", "json": f"{stem}.json"}

    def chart(self, plane: str) -> dict[str, str]:
        """The stability chart over ``plane``: the unstable-root ``counts``, its ``axes`` and crossing ``curves``."""
        stem = self.path("charts", f"chart_{plane}")
        return {"counts": f"{stem}.npy", "axes": f"{stem}.json", "curves": f"{stem}_curves.parquet"}

    def mode_chart(self, mode: str) -> dict[str, str]:
        """The stability chart of one mode of the mode sheet, by its name: as :meth:`chart`."""
        stem = self.path("modes", mode, "chart")
        return {"counts": f"{stem}.npy", "axes": f"{stem}.json", "curves": f"{stem}_curves.parquet"}

    # -- Sec. 4.1, 4.2.1: simulations ----------------------------------------------------------------------------
    def linear_run(self, run: str) -> str:
        """One linear run of Figs 12, 13, by its run name (:attr:`squeal_delay.pipeline.specs.LinearRunsSpec.runs`)."""
        return self.path("simulations", f"linear_{run}.parquet")

    def contact_run(self) -> str:
        """The contact-separation run of Fig. 16."""
        return self.path("simulations", "contact.parquet")

    # -- beyond the paper: the propensity map ------------------------------------------------------------------
    def propensity_map(self) -> dict[str, str]:
        """The gathered propensity map: its ``table`` (Parquet) and ``summary`` (JSON)."""
        stem = self.path("maps", "propensity_map")
        return {"table": f"{stem}.parquet", "summary": f"{stem}.json"}

    # -- the folders, one per kind of result: each takes a file name (which may hold a wildcard) -------------------
    def tables(self, file: str) -> str:
        """A table (CSV, JSON, Markdown) of any stage: ``results/tables/<file>``."""
        return self.path("tables", file)

    def sweeps(self, file: str) -> str:
        """A one-parameter sweep (Sec. 3.2-3.4): ``results/sweeps/<file>``."""
        return self.path("sweeps", file)

    def charts(self, file: str) -> str:
        """A two-parameter stability chart: ``results/charts/<file>``."""
        return self.path("charts", file)

    def simulations(self, file: str) -> str:
        """A time history (Sec. 4): ``results/simulations/<file>``."""
        return self.path("simulations", file)

    def maps(self, file: str) -> str:
        """A propensity map, its plan, shards and checks: ``results/maps/<file>``."""
        return self.path("maps", file)

    def orbits(self, file: str) -> str:
        """A branch of periodic orbits and its checks: ``results/orbits/<file>``."""
        return self.path("orbits", file)

    def modes(self, file: str) -> str:
        """The mode sheet's results (``<mode>/...`` for one mode): ``results/modes/<file>``."""
        return self.path("modes", file)

    def recordings(self, file: str) -> str:
        """The campaign's events (``<recording>/...`` for one recording): ``results/recordings/<file>``."""
        return self.path("recordings", file)

    def campaign(self, file: str) -> str:
        """The bundled stand-in campaign's recordings and sheet: ``results/campaign/<file>``."""
        return self.path("campaign", file)

    def coupled(self, file: str) -> str:
        """The coupled models' results (``<model>/...`` for one model of the sheet): ``results/coupled/<file>``."""
        return self.path("coupled", file)

    def notebook(self, name: str) -> str:
        """The executed notebook ``name``: ``results/notebooks/<name>.ipynb``."""
        return self.path("notebooks", f"{name}.ipynb")

    def report(self, file: str = "report.html") -> str:
        """The report (``report.html``) and Snakemake's provenance report: ``results/report/<file>``."""
        return self.path("report", file)

    # -- every stage ---------------------------------------------------------------------------------------------
    def figure(self, name: str) -> dict[str, str]:
        """A figure named after its rule: ``png`` and ``svg``."""
        stem = self.path("figures", name)
        return {"png": f"{stem}.png", "svg": f"{stem}.svg"}

    def log(self, name: str) -> str:
        """The log of the job ``name``."""
        return self.path("logs", f"{name}.log")


#: The pipeline's layout (the rules' paths are relative to the working directory).
RESULTS = ResultsLayout()
