name: first
---
name: second
...
