gamma_w: [10, 2
nu: : 0.4
