uint8 MADE=0
uint8 BROKEN=1
uint64 id
uint8 kind
