version: 1
source: {id: c, type: probe.counter, params: {count: 2}}
nodes:
  - {id: a, type: probe.add, inputs: {value: b.value}}
  - {id: b, type: probe.add, inputs: {value: a.value, b: c.value}}
