--- !!str
"just a string"
