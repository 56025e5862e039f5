% Inspection: an act at the part's place that needs the part attached and
% every connection of it plugged (R8), and leaves it as it was; it touches the
% part (R5), like an adjust (docs/reference.md, Real jobs).
%
% Reads:
%   seq(X,N,L,C), step(S), off(X,S), wires(X,K), init_plugged(X,K)
% Defines:
%   effect(inspect,attached,attached), at_site(inspect)   (also) for lists.lp and sites.lp
%   inspection(X,N)    the N-th action of part X is an inspect
%   off_after(X,N)     part X is taken off after its inspect N (so it is unplugged after it)
%   prec(S1,S2)        (also) inspect N after the plugs, or before the unplugs, of its part

% Define
effect(inspect,attached,attached).
at_site(inspect).
inspection(X,N) :- seq(X,N,_,inspect).
off_after(X,N) :- inspection(X,N), off(X,act(X,M)), M > N.
% an inspect that the part's take follows comes before its unplugs, any other after its plugs
prec(act(X,N),unplug(X,K)) :- off_after(X,N), step(unplug(X,K)).
prec(plug(X,K),act(X,N))   :- inspection(X,N), not off_after(X,N), step(plug(X,K)).

% Test
% before its take, a connection unplugged at the start is not plugged again (R8)
:- off_after(X,N), wires(X,K), not init_plugged(X,K).
