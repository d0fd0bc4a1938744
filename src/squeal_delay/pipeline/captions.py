"""The figures' captions: one source (``workflow/report/<name>.rst``) for both reports.

A caption is a Jinja2 template, as Snakemake's own report (``snakemake --report``) reads it: a value of the
configuration is written ``{{ snakemake.config.simulation.contact.delay_s }}``, so a caption states the delay the
figure was drawn at, not the default's. The notebooks' ``report.html`` shows the same text, rendered here with the
same configuration.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from pathlib import Path

__all__ = ["render_caption", "read_captions"]


def render_caption(template: str, config: Mapping) -> str:
    """The caption ``template`` rendered with the pipeline's ``config`` as ``snakemake.config``.

    Parameters
    ----------
    template : str
        The caption: text with Jinja2 expressions (Snakemake's report renders the same text the same way, with
        ``trim_blocks`` and ``lstrip_blocks``).
    config : Mapping
        The validated, completed configuration (``PipelineSpecs.config``).

    Returns
    -------
    str
        The caption as plain text, surrounding whitespace removed.

    Raises
    ------
    jinja2.TemplateError
        A template that is not valid Jinja2, or that names a key the configuration does not have
        (``StrictUndefined``: no caption ever shows an empty value).
    """
    import jinja2

    environment = jinja2.Environment(trim_blocks=True, lstrip_blocks=True, undefined=jinja2.StrictUndefined)
    return environment.from_string(template).render(snakemake={"config": config}).strip()


def read_captions(folder: str | Path, names: Iterable[str], config: Mapping) -> dict[str, str]:
    """The rendered caption of each figure in ``names``, read from ``folder/<name>.rst``.

    Parameters
    ----------
    folder : str or Path
        The captions' folder (``workflow/report``).
    names : iterable of str
        Figure names (the rules' names).
    config : Mapping
        The configuration the captions are rendered with (see :func:`render_caption`).

    Returns
    -------
    dict
        Caption text by figure name.

    Raises
    ------
    ValueError
        A caption that does not render, naming its file.
    """
    import jinja2

    captions = {}
    for name in names:
        path = Path(folder, f"{name}.rst")
        try:
            captions[name] = render_caption(path.read_text(encoding="utf-8"), config)
        except jinja2.TemplateError as err:
            raise ValueError(f"{path}: the caption does not render: {err}") from None
    return captions
