# A model is a mapping, not a list.
- object: laser-station
- units: {}
