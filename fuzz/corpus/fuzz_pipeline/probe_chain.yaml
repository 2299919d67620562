version: 1
name: probe_chain
max_in_flight: 4
on_error: abort
node_timeout_s: 2.5
vars: {n: 5, k: 2}
source: {id: counter, type: probe.counter, params: {count: ${n}}}
nodes:
  - id: add
    type: probe.add
    params: {constant: ${k}}
    inputs: {value: counter.value}
  - id: join
    type: probe.add
    inputs: {value: add.value, b: counter.value}
  - id: slow
    type: probe.slow
    params: {delay_us: 10, reorder: true}
    inputs: {value: join.value}
outputs:
  value: slow.value
