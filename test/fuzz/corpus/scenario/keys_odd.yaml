? [complex, key]
: value
? {a: b}
: c
"": empty
~: null key
