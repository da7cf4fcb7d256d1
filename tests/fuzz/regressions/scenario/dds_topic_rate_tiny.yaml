# A dds topic rate so small that base rate / rate (1e303) overflows int64 in
# the topic's divisor (dds_check, and the bridge at run): undefined behaviour
# (float-cast-overflow) instead of a refusal.
name: dds_topic_rate_tiny
duration: 1
plant: msd
signals:
  reference: {type: reference}
  external_wrench: {type: wrench}
tasks:
  controller: pid
dds:
  enabled: true
  topics: {state: {signal: state, rate: 1e-300}}
