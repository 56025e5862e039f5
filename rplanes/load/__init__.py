"""Stage 1, the model: YAML read into the dataclasses of `rplanes.model`, every problem located.

`loader` reads and resolves a model file, `validate` checks it, `schema` ships its
JSON Schema.
"""
