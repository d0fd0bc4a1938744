# Helpers shared by the rules: config validation and the conda environment.

import jsonschema
from snakemake.exceptions import WorkflowError
from snakemake.utils import validate

CONDA_ENV = "../../envs/squeal-delay.yaml"


def config_error_message(error):
    """A one-paragraph message naming the config key and what is allowed."""
    path = ".".join(str(p) for p in error.absolute_path)
    if error.validator == "additionalProperties":
        known = list(error.schema.get("properties", {}))
        unknown = sorted(set(error.instance) - set(known))
        where = f" under '{path}'" if path else ""
        return (
            f"unknown config key(s) {', '.join(repr(u) for u in unknown)}{where}; "
            f"allowed keys: {', '.join(known)}"
        )
    allowed = error.schema.get("description", "")
    text = f"config key '{path or '(top level)'}' = {error.instance!r}: {error.message}"
    if allowed:
        text += f". Allowed: {allowed}"
    if isinstance(error.instance, str) and error.validator == "type":
        try:
            float(error.instance)
            text += " (YAML reads a number such as 3e7 as text; write 3.0e+7)"
        except ValueError:
            pass
    return text


def validate_config(config):
    """Validate against the schema (filling defaults) before any job starts."""
    try:
        validate(config, schema="../schemas/config.schema.yaml")
    except WorkflowError as err:
        cause = err.__context__
        if isinstance(cause, jsonschema.ValidationError):
            message = config_error_message(cause)
            raise WorkflowError(f"Invalid configuration: {message}") from None
        raise


validate_config(config)


def mode_params():
    """The mode of Eq. (1) from the config, as keyword arguments of ModeParameters."""
    return dict(config["mode"])
