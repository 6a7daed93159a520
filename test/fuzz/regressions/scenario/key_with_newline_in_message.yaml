"bad\nkey": 1
