seed: 18446744073709551616
output: {log_every: 9007199254740993}
detection: {samples: -1}
cameras: {overhead: {latency: 8.5}}
