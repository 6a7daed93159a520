cameras: {render: {overhead_size: [1e300, 2048]}}
