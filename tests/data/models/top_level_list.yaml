# Bad: the top level is a list, not a map.
- name: bad_example
- bodies: []
