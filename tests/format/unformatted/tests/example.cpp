// Deliberately not formatted: format_catches_unformatted expects the check to name this file.
int   badly_spaced( int x ){ return x+1; }
