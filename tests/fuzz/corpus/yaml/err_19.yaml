simulate: {controller: none}
