"""Stage 1, the model: YAML read into the dataclasses of `rplanes.model`, every problem located.

`loader` reads and resolves a model file: `form` checks its form against its
JSON Schema (`schema`; `messages` words each problem), `reader` takes it into a
draft, `checks` and `validate` check what it means. `state` reads state files
the same way; `goals` reads goal strings.
"""
