name: bom
seed: 2
