# One fusion cycle: its stamp (the largest input stamp so far), its contacts, strongest first,
# and the contacts made and broken in it. Published every cycle, also when empty.
std_msgs/Header header
Contact[] contacts
ContactEvent[] events
