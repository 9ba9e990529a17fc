amcl: {ros__parameters: {max_beams: 2147483648, alpha1: .inf}}
