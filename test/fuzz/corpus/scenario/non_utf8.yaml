name: "café ÿþ"
description: "Ã( í €"
ï»¿seed: 1
