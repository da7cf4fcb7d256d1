# A task rate so small that base rate / rate (1e303) overflows int64 in the
# divisor: undefined behaviour (float-cast-overflow) instead of a refusal.
name: task_rate_tiny
duration: 1
plant: msd
signals:
  reference: {type: reference}
  external_wrench: {type: wrench}
tasks:
  controller: {plugin: pid, rate: 1e-300}
