{scenario: ../fig5_6_1.yaml, seeds: 200}
