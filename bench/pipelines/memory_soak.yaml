# Bounded memory over a long run: 10,000 frames of 1 MiB payloads (10 GiB if nothing were
# released) through a fan-out, a serial stage and a join. Peak RSS should stay near
# max_in_flight x 1 MiB above the program's baseline.
#   /usr/bin/time -v ./build/lintel run bench/pipelines/memory_soak.yaml --quiet
version: 1
name: memory_soak
max_in_flight: 8
source: {type: probe.counter, params: {count: 10000}}
nodes:
  - {id: heavy, type: probe.payload, params: {bytes: 1048576}, inputs: {value: source.value}}
  - {id: left, type: probe.add, params: {constant: 1}, inputs: {value: heavy.value}}
  - {id: right, type: probe.never_concurrent, params: {delay_us: 0}, inputs: {value: heavy.value}}
  - {id: both, type: probe.add, inputs: {value: left.value, b: right.value}}
  - {id: sink, type: probe.collect, params: {name: soak}, inputs: {value: both.value}}
